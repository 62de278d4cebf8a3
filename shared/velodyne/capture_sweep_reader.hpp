#pragma once
// Single sweeps out of a Velodyne capture, by an index: a pass folder may keep a LiDAR as the packets it sent
// (docs/dataset-format.md) instead of one PCD per sweep. Each index entry is the byte offset of the record that
// holds the sweep's first firing (PcapWriter::offset() while writing, or a scan of the file) and the sweep's
// stamp, which also fixes the hour of the sensor's microseconds-past-the-hour clock. Reading a sweep seeks there
// and decodes until the next cut.
#include <cstdint>
#include <filesystem>
#include <memory>

#include "shared/io/lidar_pcd.hpp"
#include "shared/velodyne/velodyne_calibration.hpp"
#include "shared/velodyne/velodyne_decoder.hpp"
#include "shared/velodyne/velodyne_pcap_source.hpp"

namespace rivermap::velodyne {

class CaptureSweepReader {
 public:
  /// Throws InputError naming the file (capture, calibration).
  CaptureSweepReader(const std::filesystem::path& capture, VelodyneModel model, const VelodyneCalibration& calibration,
                     VelodynePorts ports = {}, DecoderSettings settings = {});
  ~CaptureSweepReader();

  /// The sweep whose first firing is in the record at `offset` and happened at `stamp_s` [UTC s] (within a
  /// few milliseconds); points in the sensor frame at that firing, t from it. Throws InputError naming the
  /// file when no complete sweep starts there.
  void read(std::uint64_t offset, double stamp_s, io::LidarCloud& cloud);

 private:
  std::filesystem::path path_;
  VelodyneModel model_;
  VelodyneCalibration calibration_;
  VelodynePorts ports_;
  DecoderSettings settings_;
  std::unique_ptr<VelodynePcapSource> source_;
  std::vector<Sweep> completed_;
};

}  // namespace rivermap::velodyne
