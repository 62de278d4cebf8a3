#pragma once
// Velodyne data packets to sweeps. Each return becomes a point in the ROS velodyne frame (x forward at azimuth
// 0, y left, z up), with the laser's ring (0 = lowest beam), its reflectivity as intensity, and t = seconds
// since the sweep's first firing. A sweep ends where the firing azimuth crosses the cut azimuth (0 = front);
// the first sweep of a stream starts mid-turn and the last one ends where the data ends (starts_at_cut /
// ends_at_cut say so). Points keep the firing order (block, channel), as the sensor sends them.
//
// Geometry per return, as the ROS velodyne_pointcloud driver (rawdata.cc) models the calibration:
//   a  = firing azimuth - rot_correction (clockwise), d = raw * distance_resolution + dist_correction
//   xy = d cos(vert) - vert_offset sin(vert)
//   x  = xy cos(a) + horiz_offset sin(a),  y = -(xy sin(a) - horiz_offset cos(a)),  z = d sin(vert) + vert_offset cos(vert)
// with the two-point distance correction (dist_correction_x/_y) when the calibration says it is available.
// The firing azimuth of each return is interpolated between its block's azimuth and the next block's by the
// return's firing time (AzimuthModel::kPerLaserTiming), or, as PCL's grabbers do, taken per firing sequence
// (kPerFiringSequence; kPclCompatible also cuts it to whole 0.01 deg from the packet's first block step, as they do).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "shared/velodyne/velodyne_calibration.hpp"
#include "shared/velodyne/velodyne_model.hpp"
#include "shared/velodyne/velodyne_packet.hpp"
#include "shared/io/lidar_pcd.hpp"

namespace rivermap::velodyne {

enum class AzimuthModel {
  kPerLaserTiming,     ///< each return at its own firing time's azimuth (the manuals' and ROS's model)
  kPerFiringSequence,  ///< one azimuth per firing sequence: block azimuth, + half a block step for the VLP-16's second
  kPclCompatible,      ///< one azimuth per firing sequence, quantised exactly as PCL's VLPGrabber/HDLGrabber do, for
                       ///< comparisons: block azimuth + half the packet's first block step, cut to whole 0.01 deg
};

enum class DualReturns {
  kBoth,       ///< both returns; the second is dropped when it repeats the first one's distance
  kLast,       ///< the last return only
  kStrongest,  ///< the return with the higher reflectivity
};

struct DecoderSettings {
  double min_range_m = 0.0;  ///< returns closer than this are dropped (raw distance 0 = no return, always dropped)
  double max_range_m = std::numeric_limits<double>::infinity();
  AzimuthModel azimuth = AzimuthModel::kPerLaserTiming;
  DualReturns dual = DualReturns::kBoth;
  double cut_azimuth_deg = 0.0;  ///< sweeps start where the firing azimuth passes this (clockwise from the front)
};

struct Sweep {
  double stamp_s = 0.0;  ///< time of the sweep's first firing (same clock as the packet stamps given)
  io::LidarCloud cloud;
  ReturnMode return_mode = ReturnMode::kStrongest;
  std::size_t packets = 0;
  double coverage_deg = 0.0;  ///< azimuth swept from the first firing to the last
  bool starts_at_cut = false;
  bool ends_at_cut = false;
  bool complete() const { return starts_at_cut && ends_at_cut; }
};

struct DecoderStats {
  std::size_t packets = 0;              ///< data packets decoded
  std::size_t wrong_size = 0;           ///< refused: not 1206 bytes
  std::size_t bad_block_flag = 0;       ///< refused: a block without the 0xFFEE flag (not a VLP/HDL-32 packet)
  std::size_t unknown_return_mode = 0;  ///< refused: return mode byte not 0x37/0x38/0x39
  std::size_t product_mismatch = 0;     ///< decoded, but the product id is not the configured model's
  std::size_t returns = 0, no_return = 0, out_of_range = 0, duplicate_dual = 0, points = 0, sweeps = 0;
};

enum class PacketStatus { kDecoded, kWrongSize, kBadBlockFlag, kUnknownReturnMode };

class VelodyneDecoder {
 public:
  /// Throws InputError when the calibration does not have the model's laser count.
  VelodyneDecoder(VelodyneModel model, VelodyneCalibration calibration, DecoderSettings settings = {});

  /// Decodes one data packet whose first firing happened at `packet_stamp_s`; sweeps it completes are appended
  /// to `completed`. A refused packet changes nothing but the counters.
  PacketStatus addPacket(const std::uint8_t* data, std::size_t size, double packet_stamp_s,
                         std::vector<Sweep>& completed);
  /// Completes the sweep in progress (if it has any point).
  void finish(std::vector<Sweep>& completed);

  VelodyneModel model() const { return model_; }
  const DecoderStats& stats() const { return stats_; }

 private:
  struct LaserTrig {
    double cos_vert, sin_vert, rot_rad;
  };
  struct Firing;
  struct Direction {
    double sin, cos;  ///< of the clockwise azimuth less the laser's rot_correction
  };

  void decodeFiring(const DataPacket& packet, const Firing& firing, double packet_stamp_s);
  void emit(const LaserCalibration& laser, const LaserTrig& trig, RawReturn raw, Direction azimuth, float t_s);
  void startSweep(double stamp_s, bool at_cut, double relative_azimuth, ReturnMode mode);
  void completeSweep(bool at_cut, std::vector<Sweep>& completed);

  VelodyneModel model_;
  VelodyneCalibration calibration_;
  DecoderSettings settings_;
  std::vector<LaserTrig> trig_;
  double channel_fraction_[kChannelsPerBlock] = {};  ///< of the block step, at which each channel fires
  double channel_sin_[kChannelsPerBlock] = {}, channel_cos_[kChannelsPerBlock] = {};  ///< this packet's
  DecoderStats stats_;
  Sweep sweep_;
  bool in_sweep_ = false;
  bool counted_in_sweep_ = false;  ///< the current packet is counted in sweep_.packets
  std::size_t expected_points_ = 0;
  double sweep_packet_stamp_s_ = 0.0, sweep_first_offset_s_ = 0.0;  ///< the sweep's first firing, in parts  ///< capacity to reserve for the next sweep
  double first_relative_azimuth_ = 0.0, last_relative_azimuth_ = 0.0;  ///< [0.01 deg] past the cut
  std::vector<Sweep>* completed_ = nullptr;
};

}  // namespace rivermap::velodyne
