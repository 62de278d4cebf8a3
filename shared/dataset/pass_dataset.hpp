#pragma once
// Reading a pass folder: the manifest, the frame indices, frames, ground truth and labels, with every
// referenced file checked on open so that a broken dataset fails early with the file's name.
#include <filesystem>
#include <map>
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
  std::filesystem::path framePath(const std::string& lidar, std::size_t index) const;
  void loadFrame(const std::string& lidar, std::size_t index, io::LidarCloud& cloud) const;
  std::filesystem::path resolve(const std::string& relative) const { return folder_ / relative; }

  Trajectory lidarGroundTruth(const std::string& lidar) const;
  std::vector<SectionLabel> labels() const;

 private:
  std::filesystem::path folder_;
  PassManifest manifest_;
  std::map<std::string, std::vector<FrameEntry>> frames_;
};

}  // namespace rivermap::dataset
