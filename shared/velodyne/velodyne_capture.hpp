#pragma once
// A Velodyne capture file decoded into sweeps with UTC stamps, in two passes: a survey (position packets: PPS
// state and $GPRMC; the first data packet's capture time) that settles the clock, then the decoding.
//
// The time rule (docs/sensors.md): LidarClock::kAuto uses the sensor's clock as UTC when any position packet
// reports PPS locked, else the host clock. For the UTC clock the missing hour comes from a reference time: the
// first $GPRMC with a date in the position packets; else the capture time of the first data packet, moved
// into the GNSS log's span when a log is given and the capture time lies outside it (a host clock that was
// off). The hour is the one that puts the first packet nearest the reference.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "shared/velodyne/pcap_reader.hpp"
#include "shared/velodyne/velodyne_clock.hpp"
#include "shared/velodyne/velodyne_decoder.hpp"
#include "shared/velodyne/velodyne_pcap_source.hpp"

namespace rivermap::velodyne {

struct CaptureSurvey {
  std::size_t data_packets = 0, position_packets = 0;
  bool pps_locked = false;                    ///< any position packet said PPS locked
  std::optional<double> rmc_stamp_s;          ///< first $GPRMC with a date in the position packets [UTC s]
  std::optional<double> first_data_host_s;    ///< capture time of the first data packet [UTC s]
  std::optional<double> last_data_host_s;
  std::vector<std::string> position_nmea;     ///< the position packets' sentences, consecutive repeats dropped
};

/// Throws InputError as PcapReader does.
CaptureSurvey surveyVelodyneCapture(const std::filesystem::path& path, const VelodynePorts& ports = {});

struct TimeSpan {
  double first_s = 0.0, last_s = 0.0;
};

/// The reference time for the hour, by the rule above; nullopt when the capture has no data packet.
std::optional<double> hourReference_s(const CaptureSurvey& survey, const std::optional<TimeSpan>& gnss_log_span);
/// kAuto resolved by the rule above.
LidarClock resolveClock(LidarClock requested, const CaptureSurvey& survey);

struct CaptureOptions {
  VelodynePorts ports;
  DecoderSettings decoder;
  LidarClock clock = LidarClock::kHost;  ///< resolved (not kAuto)
  double hour_reference_s = 0.0;          ///< for kGnss
};

struct CaptureResult {
  DecoderStats decoder;
  SourceStats source;
  PcapStats pcap;
  std::size_t sweeps = 0;
  std::optional<double> first_stamp_s, last_stamp_s;  ///< first firing of the first sweep, last point's time
};

using SweepHandler = std::function<void(Sweep&& sweep)>;
/// Called every `every_packets` data packets with the packets decoded so far.
using PacketProgress = std::function<void(std::size_t packets)>;

CaptureResult decodeVelodyneCapture(const std::filesystem::path& path, VelodyneModel model,
                                    const VelodyneCalibration& calibration, const CaptureOptions& options,
                                    const SweepHandler& on_sweep, const PacketProgress& progress = {},
                                    std::size_t every_packets = 1000);

/// All sweeps of a capture in memory, host clock (tests and small captures).
std::vector<Sweep> readVelodyneSweeps(const std::filesystem::path& path, VelodyneModel model,
                                      const VelodyneCalibration& calibration, const DecoderSettings& settings = {},
                                      CaptureResult* result = nullptr);

}  // namespace rivermap::velodyne
