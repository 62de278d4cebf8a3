#include "shared/velodyne/velodyne_capture.hpp"

#include <algorithm>
#include <cmath>

#include "shared/nmea/nmea_log.hpp"
#include "shared/nmea/nmea_sentence.hpp"

namespace rivermap::velodyne {
namespace {

void notePositionPacket(const PositionPacket& position, CaptureSurvey& survey, nmea::NmeaParser& parser) {
  if (position.pps == PpsStatus::kLocked) survey.pps_locked = true;
  if (position.nmea.empty()) return;
  if (survey.position_nmea.empty() || survey.position_nmea.back() != position.nmea)
    survey.position_nmea.push_back(position.nmea);
  if (survey.rmc_stamp_s) return;
  std::vector<nmea::GnssFix> fixes;
  parser.feed(position.nmea, fixes);
  parser.finish(fixes);
  for (const auto& fix : fixes)
    if (std::isfinite(fix.stamp_s) && !survey.rmc_stamp_s) survey.rmc_stamp_s = fix.stamp_s;
}

}  // namespace

CaptureSurvey surveyVelodyneCapture(const std::filesystem::path& path, const VelodynePorts& ports) {
  VelodynePcapSource source(path, ports);
  CaptureSurvey survey;
  nmea::NmeaParser parser;
  VelodynePacket packet;
  while (source.next(packet)) {
    if (packet.kind == PacketKind::kData) {
      ++survey.data_packets;
      if (!survey.first_data_host_s) survey.first_data_host_s = packet.host_stamp_s;
      survey.last_data_host_s = packet.host_stamp_s;
      continue;
    }
    ++survey.position_packets;
    if (const auto position = parsePositionPacket(packet.data, packet.size))
      notePositionPacket(*position, survey, parser);
  }
  return survey;
}

std::optional<double> hourReference_s(const CaptureSurvey& survey, const std::optional<TimeSpan>& gnss_log_span) {
  if (survey.rmc_stamp_s) return survey.rmc_stamp_s;
  if (!survey.first_data_host_s) return std::nullopt;
  double reference_s = *survey.first_data_host_s;
  if (gnss_log_span) reference_s = std::clamp(reference_s, gnss_log_span->first_s, gnss_log_span->last_s);
  return reference_s;
}

LidarClock resolveClock(LidarClock requested, const CaptureSurvey& survey) {
  if (requested != LidarClock::kAuto) return requested;
  return survey.pps_locked ? LidarClock::kGnss : LidarClock::kHost;
}

CaptureResult decodeVelodyneCapture(const std::filesystem::path& path, VelodyneModel model,
                                    const VelodyneCalibration& calibration, const CaptureOptions& options,
                                    const SweepHandler& on_sweep, const PacketProgress& progress,
                                    std::size_t every_packets) {
  VelodynePcapSource source(path, options.ports);
  VelodyneDecoder decoder(model, calibration, options.decoder);
  VelodyneClock clock(options.clock, options.hour_reference_s);
  CaptureResult result;
  std::vector<Sweep> completed;
  const auto hand_over = [&] {
    for (auto& sweep : completed) {
      if (!result.first_stamp_s) result.first_stamp_s = sweep.stamp_s;
      result.last_stamp_s = sweep.stamp_s + (sweep.cloud.empty() ? 0.0 : sweep.cloud.back().t);
      ++result.sweeps;
      on_sweep(std::move(sweep));
    }
    completed.clear();
  };
  VelodynePacket packet;
  std::size_t data_packets = 0;
  while (source.next(packet)) {
    if (packet.kind != PacketKind::kData) continue;
    const auto header = parseDataPacket(packet.data, packet.size);
    const double stamp_s = clock.stamp_s(header->stamp_us_past_hour, packet.host_stamp_s);
    decoder.addPacket(packet.data, packet.size, stamp_s, completed);
    hand_over();
    if (progress && ++data_packets % every_packets == 0) progress(data_packets);
  }
  decoder.finish(completed);
  hand_over();
  result.decoder = decoder.stats();
  result.source = source.stats();
  result.pcap = source.pcapStats();
  return result;
}

std::vector<Sweep> readVelodyneSweeps(const std::filesystem::path& path, VelodyneModel model,
                                      const VelodyneCalibration& calibration, const DecoderSettings& settings,
                                      CaptureResult* result) {
  CaptureOptions options;
  options.decoder = settings;
  std::vector<Sweep> sweeps;
  const CaptureResult decoded =
      decodeVelodyneCapture(path, model, calibration, options, [&](Sweep&& sweep) { sweeps.push_back(std::move(sweep)); });
  if (result) *result = decoded;
  return sweeps;
}

}  // namespace rivermap::velodyne
