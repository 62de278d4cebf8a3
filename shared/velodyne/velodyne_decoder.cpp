#include "shared/velodyne/velodyne_decoder.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "shared/core/input_error.hpp"

namespace rivermap::velodyne {
namespace {

constexpr double kUnitsToRad = M_PI / 18000.0;  // azimuth counts of 0.01 deg
// Blocks more than 5 degrees apart are not one rotation's neighbours (a corrupt azimuth): interpolating across
// them would smear the points.
constexpr double kMaxBlockStep_units = 500.0;
// ROS's two-point distance correction: calibrated at x = 2.4 m and y = 1.93 m, and at 25.04 m on both axes.
constexpr double kTwoPointX_m = 2.4, kTwoPointY_m = 1.93, kTwoPointFar_m = 25.04;

double azimuthStep_units(std::uint16_t from, std::uint16_t to) {
  return static_cast<double>((to + kAzimuthUnits - from) % kAzimuthUnits);
}

// The rotation rate over the whole packet: single block steps jitter by several 0.01 deg (the encoder is read
// once per block), the mean over eleven steps does not. 0 when the blocks are not one rotation's neighbours.
double meanBlockStep_units(const DataPacket& packet, int step) {
  const int last = kBlocksPerPacket - step;
  const double total = azimuthStep_units(packet.blocks[0].azimuth, packet.blocks[last].azimuth);
  const double mean = total / (last / step);
  return mean <= kMaxBlockStep_units ? mean : 0.0;
}

double positiveModulo(double value, double modulus) {
  const double r = std::fmod(value, modulus);
  return r < 0 ? r + modulus : r;
}

}  // namespace

struct VelodyneDecoder::Firing {
  int block = 0;           ///< the block holding the (last) return; the strongest is block + 1 in dual mode
  bool dual = false;
  double step_units = 0;   ///< azimuth advance to the next firing's block [0.01 deg]
  ReturnMode mode = ReturnMode::kStrongest;
};

VelodyneDecoder::VelodyneDecoder(VelodyneModel model, VelodyneCalibration calibration, DecoderSettings settings)
    : model_(model), calibration_(std::move(calibration)), settings_(settings) {
  if (static_cast<int>(calibration_.lasers.size()) != laserCount(model_))
    throw InputError("Velodyne calibration has " + std::to_string(calibration_.lasers.size()) + " lasers, a " +
                     std::string(toString(model_)) + " has " + std::to_string(laserCount(model_)));
  for (const auto& laser : calibration_.lasers)
    trig_.push_back({std::cos(laser.vert_correction_rad), std::sin(laser.vert_correction_rad), laser.rot_correction_rad});
  const int sequences = sequencesPerBlock(model_);
  // kPclCompatible: 0, its sequence azimuths are cut to whole 0.01 deg per firing (decodeFiring).
  for (int c = 0; c < kChannelsPerBlock; ++c) {
    switch (settings_.azimuth) {
      case AzimuthModel::kPerLaserTiming:
        channel_fraction_[c] = (firingOffset_s(model_, false, 0, c) - firingOffset_s(model_, false, 0, 0)) / blockDuration_s(model_);
        break;
      case AzimuthModel::kPerFiringSequence:
        channel_fraction_[c] = static_cast<double>(c / (kChannelsPerBlock / sequences)) / sequences;
        break;
      case AzimuthModel::kPclCompatible: channel_fraction_[c] = 0.0; break;
    }
  }
}

PacketStatus VelodyneDecoder::addPacket(const std::uint8_t* data, std::size_t size, double packet_stamp_s,
                                        std::vector<Sweep>& completed) {
  const auto packet = parseDataPacket(data, size);
  if (!packet) {
    ++stats_.wrong_size;
    return PacketStatus::kWrongSize;
  }
  for (const auto& block : packet->blocks) {
    if (block.flag != kBlockFlag || block.azimuth >= kAzimuthUnits) {
      ++stats_.bad_block_flag;
      return PacketStatus::kBadBlockFlag;
    }
  }
  const auto mode = returnModeFromByte(packet->return_mode);
  if (!mode) {
    ++stats_.unknown_return_mode;
    return PacketStatus::kUnknownReturnMode;
  }
  if (packet->product_id != productId(model_)) ++stats_.product_mismatch;
  ++stats_.packets;
  completed_ = &completed;
  counted_in_sweep_ = false;

  const bool dual = *mode == ReturnMode::kDual;
  const int step = dual ? 2 : 1;
  // PCL's grabbers take the packet's first block step as it is (jitter, corrupt azimuths and all).
  const double step_units = settings_.azimuth == AzimuthModel::kPclCompatible
                                ? azimuthStep_units(packet->blocks[0].azimuth, packet->blocks[step].azimuth)
                                : meanBlockStep_units(*packet, step);
  // Each channel's azimuth past its block's, less its rot_correction, is the same in every block of a packet:
  // its sine and cosine once per packet, and per return only the angle sum with the block's azimuth.
  for (int c = 0; c < kChannelsPerBlock; ++c) {
    const double delta_rad = step_units * channel_fraction_[c] * kUnitsToRad - trig_[static_cast<size_t>(c % laserCount(model_))].rot_rad;
    channel_sin_[c] = std::sin(delta_rad);
    channel_cos_[c] = std::cos(delta_rad);
  }
  for (int b = 0; b < kBlocksPerPacket; b += step) decodeFiring(*packet, Firing{b, dual, step_units, *mode}, packet_stamp_s);
  completed_ = nullptr;
  return PacketStatus::kDecoded;
}

void VelodyneDecoder::decodeFiring(const DataPacket& packet, const Firing& firing, double packet_stamp_s) {
  const int sequences = sequencesPerBlock(model_);
  const int per_sequence = kChannelsPerBlock / sequences;
  const int lasers = laserCount(model_);
  const RawBlock& first = packet.blocks[firing.block];
  const RawBlock* second = firing.dual ? &packet.blocks[firing.block + 1] : nullptr;
  const bool pcl = settings_.azimuth == AzimuthModel::kPclCompatible;
  const double block_rad = first.azimuth * kUnitsToRad;
  double sin_sequence = std::sin(block_rad), cos_sequence = std::cos(block_rad);  // kPclCompatible: per sequence
  const double cut_units = settings_.cut_azimuth_deg * 100.0;

  for (int seq = 0; seq < sequences; ++seq) {
    double sequence_units = first.azimuth + firing.step_units * seq / sequences;
    if (pcl && seq > 0) {  // PCL passes it as its uint16 lookup index: cut (not rounded) to whole 0.01 deg
      sequence_units = std::floor(sequence_units);
      sin_sequence = std::sin(sequence_units * kUnitsToRad);
      cos_sequence = std::cos(sequence_units * kUnitsToRad);
    }
    const double relative = positiveModulo(sequence_units - cut_units, kAzimuthUnits);
    const double sequence_offset_s = firingOffset_s(model_, firing.dual, firing.block, seq * per_sequence);
    const bool wrap = in_sweep_ && last_relative_azimuth_ - relative > kAzimuthUnits / 2;  // not encoder jitter
    if (wrap) completeSweep(true, *completed_);
    if (!in_sweep_) {
      startSweep(packet_stamp_s + sequence_offset_s, wrap, relative, firing.mode);
      sweep_packet_stamp_s_ = packet_stamp_s;
      sweep_first_offset_s_ = sequence_offset_s;
    }
    last_relative_azimuth_ = relative;
    if (!counted_in_sweep_) {
      ++sweep_.packets;
      counted_in_sweep_ = true;
    }
    // Packet stamps and offsets apart, so that the first firing gets t = 0 exactly.
    const double packet_to_sweep_s = packet_stamp_s - sweep_packet_stamp_s_;
    for (int c = seq * per_sequence; c < (seq + 1) * per_sequence; ++c) {
      const int laser = c % lasers;
      const double offset_s = firingOffset_s(model_, firing.dual, firing.block, c);
      const Direction azimuth{sin_sequence * channel_cos_[c] + cos_sequence * channel_sin_[c],
                              cos_sequence * channel_cos_[c] - sin_sequence * channel_sin_[c]};
      const auto t_s = static_cast<float>(packet_to_sweep_s + (offset_s - sweep_first_offset_s_));
      const auto& calibration = calibration_.lasers[static_cast<size_t>(laser)];
      const auto& trig = trig_[static_cast<size_t>(laser)];
      const RawReturn last = first.returns[c];
      if (!second) {
        emit(calibration, trig, last, azimuth, t_s);
        continue;
      }
      const RawReturn other = second->returns[c];
      switch (settings_.dual) {
        case DualReturns::kLast: emit(calibration, trig, last, azimuth, t_s); break;
        case DualReturns::kStrongest:
          emit(calibration, trig, other.reflectivity >= last.reflectivity ? other : last, azimuth, t_s);
          break;
        case DualReturns::kBoth:
          emit(calibration, trig, last, azimuth, t_s);
          if (other.distance == last.distance) {
            ++stats_.duplicate_dual;
          } else {
            emit(calibration, trig, other, azimuth, t_s);
          }
          break;
      }
    }
  }
}

void VelodyneDecoder::emit(const LaserCalibration& laser, const LaserTrig& trig, RawReturn raw, Direction azimuth,
                           float t_s) {
  ++stats_.returns;
  if (raw.distance == 0) {
    ++stats_.no_return;
    return;
  }
  const double d = raw.distance * calibration_.distance_resolution_m + laser.dist_correction_m;
  if (d < settings_.min_range_m || d > settings_.max_range_m) {
    ++stats_.out_of_range;
    return;
  }
  const double sin_a = azimuth.sin, cos_a = azimuth.cos;
  const double vo = laser.vert_offset_correction_m, ho = laser.horiz_offset_correction_m;
  double d_x = d, d_y = d;  // ROS's two-point correction uses a different distance along each axis
  if (laser.two_pt_correction_available) {
    const double xy = d * trig.cos_vert - vo * trig.sin_vert;
    const double xx = std::abs(xy * sin_a - ho * cos_a), yy = std::abs(xy * cos_a + ho * sin_a);
    const double dc = laser.dist_correction_m;
    d_x += (dc - laser.dist_correction_x_m) * (xx - kTwoPointX_m) / (kTwoPointFar_m - kTwoPointX_m) +
           laser.dist_correction_x_m - dc;
    d_y += (dc - laser.dist_correction_y_m) * (yy - kTwoPointY_m) / (kTwoPointFar_m - kTwoPointY_m) +
           laser.dist_correction_y_m - dc;
  }
  // Velodyne's manual frame has X right and Y front; ROS's has x front and y left.
  const double right = (d_x * trig.cos_vert - vo * trig.sin_vert) * sin_a - ho * cos_a;
  const double front = (d_y * trig.cos_vert - vo * trig.sin_vert) * cos_a + ho * sin_a;
  io::LidarPoint point;
  point.x = static_cast<float>(front);
  point.y = static_cast<float>(-right);
  point.z = static_cast<float>(d_y * trig.sin_vert + vo * trig.cos_vert);
  point.intensity = raw.reflectivity;
  point.ring = laser.ring;
  point.t = t_s;
  sweep_.cloud.push_back(point);
  ++stats_.points;
}

void VelodyneDecoder::startSweep(double stamp_s, bool at_cut, double relative_azimuth, ReturnMode mode) {
  const size_t expected = sweep_.cloud.capacity();
  sweep_ = Sweep{};
  sweep_.cloud.reserve(expected > 0 ? expected : expected_points_);
  sweep_.stamp_s = stamp_s;
  sweep_.starts_at_cut = at_cut;
  sweep_.return_mode = mode;
  in_sweep_ = true;
  counted_in_sweep_ = false;
  first_relative_azimuth_ = relative_azimuth;
}

void VelodyneDecoder::completeSweep(bool at_cut, std::vector<Sweep>& completed) {
  if (!in_sweep_) return;
  in_sweep_ = false;
  if (sweep_.cloud.empty()) return;
  sweep_.ends_at_cut = at_cut;
  sweep_.coverage_deg = (last_relative_azimuth_ - first_relative_azimuth_) / 100.0;
  expected_points_ = sweep_.cloud.size() + sweep_.cloud.size() / 8;
  ++stats_.sweeps;
  completed.push_back(std::move(sweep_));
  sweep_ = Sweep{};
}

void VelodyneDecoder::finish(std::vector<Sweep>& completed) { completeSweep(false, completed); }

}  // namespace rivermap::velodyne
