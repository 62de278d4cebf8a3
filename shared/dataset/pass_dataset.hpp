#pragma once
// Reading a pass folder: the manifest, the frame indices, frames, ground truth and labels, with every
// referenced file checked on open so that a broken dataset fails early with the file's name.
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "shared/core/section_kind.hpp"
#include "shared/core/trajectory.hpp"
#include "shared/dataset/frame_index.hpp"
#include "shared/dataset/pass_manifest.hpp"
#include "shared/io/lidar_pcd.hpp"

namespace rivermap::dataset {

class PassDataset {
 public:
  /// Throws InputError naming the missing or malformed file.
  static PassDataset open(const std::filesystem::path& folder);

  const std::filesystem::path& folder() const { return folder_; }
  const PassManifest& manifest() const { return manifest_; }
  const std::vector<FrameEntry>& frames(const std::string& lidar) const;
  /// The PCD file of a sweep (LiDARs kept as PCD sweeps; throws InputError for one kept as a capture).
  std::filesystem::path framePath(const std::string& lidar, std::size_t index) const;
  /// One sweep, from its PCD or decoded from the capture (safe to call from several threads).
  void loadFrame(const std::string& lidar, std::size_t index, io::LidarCloud& cloud) const;
  /// Whether the LiDAR is kept as a capture (manifest `capture`), not as PCD sweeps.
  bool isCapture(const std::string& lidar) const { return !manifest_.lidar(lidar).capture.empty(); }
  std::filesystem::path resolve(const std::string& relative) const { return folder_ / relative; }

  Trajectory lidarGroundTruth(const std::string& lidar) const;
  std::vector<SectionLabel> labels() const;

 private:
  std::filesystem::path folder_;
  PassManifest manifest_;
  std::map<std::string, std::vector<FrameEntry>> frames_;
  struct CaptureFrames;  ///< an open capture and its decoder, shared by copies of the dataset
  std::map<std::string, std::shared_ptr<CaptureFrames>> captures_;
  static std::shared_ptr<CaptureFrames> openCapture(const std::filesystem::path& folder, const LidarEntry& lidar);
};

/// The byte offset a capture's frame index gives for a sweep ("@<offset>"); throws InputError naming `where`.
std::uint64_t captureOffset(const FrameEntry& frame, const std::string& where);

}  // namespace rivermap::dataset
