#include "shared/dataset/pass_dataset.hpp"

#include <mutex>

#include "shared/core/input_error.hpp"
#include "shared/io/section_labels_csv.hpp"
#include "shared/io/tum_trajectory.hpp"
#include "shared/velodyne/capture_sweep_reader.hpp"

namespace rivermap::dataset {

namespace {
void requireFile(const std::filesystem::path& path, const std::string& what) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path.string() + ": missing (" + what + ")");
}
}  // namespace

struct PassDataset::CaptureFrames {
  std::mutex mutex;  // one decoder per capture; sweeps decode one at a time
  std::unique_ptr<velodyne::CaptureSweepReader> reader;
};

std::uint64_t captureOffset(const FrameEntry& frame, const std::string& where) {
  const std::string& f = frame.file;
  if (f.size() < 2 || f[0] != '@' || f.find_first_not_of("0123456789", 1) != std::string::npos)
    throw InputError(where + ": frame " + std::to_string(frame.index) + ": file '" + f + "' is not a capture offset '@<bytes>'");
  return std::stoull(f.substr(1));
}

PassDataset PassDataset::open(const std::filesystem::path& folder) {
  PassDataset d;
  d.folder_ = folder;
  const auto manifest_path = folder / "manifest.json";
  requireFile(manifest_path, "the pass manifest");
  d.manifest_ = readManifest(manifest_path);
  for (const auto& lidar : d.manifest_.lidars) {
    const auto dir = folder / lidar.frames_dir;
    requireFile(dir / "frames.csv", "frame index of " + lidar.name);
    auto frames = readFrameIndex(dir / "frames.csv");
    if (!lidar.capture.empty()) {
      d.captures_[lidar.name] = openCapture(folder, lidar);
      for (const auto& f : frames) captureOffset(f, (dir / "frames.csv").string());
    } else {
      for (const auto& f : frames) requireFile(dir / f.file, "frame " + std::to_string(f.index) + " of " + lidar.name);
    }
    if (!lidar.ground_truth.empty()) requireFile(folder / lidar.ground_truth, "ground truth of " + lidar.name);
    d.frames_[lidar.name] = std::move(frames);
  }
  requireFile(folder / d.manifest_.gnss.log, "GNSS log");
  if (!d.manifest_.labels.empty()) requireFile(folder / d.manifest_.labels, "section labels");
  if (!d.manifest_.gnss.ground_truth.empty()) requireFile(folder / d.manifest_.gnss.ground_truth, "antenna ground truth");
  if (!d.manifest_.body_ground_truth.empty()) requireFile(folder / d.manifest_.body_ground_truth, "body ground truth");
  if (!d.manifest_.gnss_truth.empty()) requireFile(folder / d.manifest_.gnss_truth, "GNSS epoch truth");
  if (!d.manifest_.world.empty()) requireFile(folder / d.manifest_.world, "world description");
  return d;
}

const std::vector<FrameEntry>& PassDataset::frames(const std::string& lidar) const {
  const auto it = frames_.find(lidar);
  if (it == frames_.end()) throw InputError(folder_.string() + ": no lidar named '" + lidar + "'");
  return it->second;
}

std::filesystem::path PassDataset::framePath(const std::string& lidar, std::size_t index) const {
  if (isCapture(lidar))
    throw InputError(folder_.string() + ": " + lidar + " is kept as a capture (" + manifest_.lidar(lidar).capture +
                     "), not as PCD sweeps");
  const auto& list = frames(lidar);
  if (index >= list.size())
    throw InputError(folder_.string() + ": " + lidar + " has " + std::to_string(list.size()) + " frames, asked for " +
                     std::to_string(index));
  return folder_ / manifest_.lidar(lidar).frames_dir / list[index].file;
}

void PassDataset::loadFrame(const std::string& lidar, std::size_t index, io::LidarCloud& cloud) const {
  const auto capture = captures_.find(lidar);
  if (capture == captures_.end()) return io::readLidarPcd(framePath(lidar, index), cloud);
  const auto& list = frames(lidar);
  if (index >= list.size())
    throw InputError(folder_.string() + ": " + lidar + " has " + std::to_string(list.size()) + " frames, asked for " +
                     std::to_string(index));
  const std::uint64_t offset = captureOffset(list[index], lidar + " frames.csv");
  std::lock_guard<std::mutex> lock(capture->second->mutex);
  capture->second->reader->read(offset, list[index].stamp_s, cloud);
}

std::shared_ptr<PassDataset::CaptureFrames> PassDataset::openCapture(const std::filesystem::path& folder,
                                                                     const LidarEntry& lidar) {
  const auto model = velodyne::parseVelodyneModel(lidar.model);
  if (!model) throw InputError(folder.string() + ": lidar " + lidar.name + ": unknown model '" + lidar.model + "'");
  requireFile(folder / lidar.capture, "capture of " + lidar.name);
  velodyne::VelodyneCalibration calibration = velodyne::nominalCalibration(*model);
  if (!lidar.calibration.empty()) {
    requireFile(folder / lidar.calibration, "calibration of " + lidar.name);
    calibration = velodyne::readVelodyneCalibration(folder / lidar.calibration, *model);
  }
  auto frames = std::make_shared<CaptureFrames>();
  const velodyne::VelodynePorts ports{static_cast<std::uint16_t>(lidar.data_port), static_cast<std::uint16_t>(lidar.position_port)};
  frames->reader = std::make_unique<velodyne::CaptureSweepReader>(folder / lidar.capture, *model, calibration, ports);
  return frames;
}

Trajectory PassDataset::lidarGroundTruth(const std::string& lidar) const {
  const auto& entry = manifest_.lidar(lidar);
  if (entry.ground_truth.empty()) throw InputError(folder_.string() + ": " + lidar + " has no ground truth");
  return io::readTum(folder_ / entry.ground_truth);
}

std::vector<SectionLabel> PassDataset::labels() const {
  if (manifest_.labels.empty()) throw InputError(folder_.string() + ": the pass has no section labels");
  return io::readSectionLabels(folder_ / manifest_.labels);
}

}  // namespace rivermap::dataset
