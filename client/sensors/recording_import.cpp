#include "client/sensors/recording_import.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <set>

#include "shared/core/input_error.hpp"
#include "shared/dataset/frame_index.hpp"
#include "shared/dataset/pass_dataset.hpp"
#include "shared/dataset/pass_manifest.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/lidar_pcd.hpp"

namespace rivermap::sensors {

using velodyne::CaptureOptions;
using velodyne::Sweep;
using velodyne::TimeSpan;
using velodyne::VelodyneCalibration;
namespace {

namespace fs = std::filesystem;
constexpr std::size_t kProgressEvery = 200;  // packets; a VLP-16 sends ~754 per second

void checkInputs(const ImportSettings& settings) {
  if (settings.lidars.empty()) throw InputError("import: no LiDAR capture given");
  std::set<std::string> names;
  for (const auto& lidar : settings.lidars) {
    const bool plain = !lidar.name.empty() && std::all_of(lidar.name.begin(), lidar.name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    if (!plain) throw InputError("LiDAR name '" + lidar.name + "': use letters, digits, '_' and '-' only");
    if (!names.insert(lidar.name).second) throw InputError("LiDAR name '" + lidar.name + "' is given twice");
    if (!fs::is_regular_file(lidar.capture)) throw InputError(lidar.capture.string() + ": no such capture file");
  }
  if (settings.gnss_log && !fs::is_regular_file(*settings.gnss_log))
    throw InputError(settings.gnss_log->string() + ": no such GNSS log");
  if (settings.output.filename().empty()) throw InputError("import: the output folder needs a name");
}

std::optional<TimeSpan> stampSpan(const std::vector<nmea::GnssFix>& fixes) {
  std::optional<TimeSpan> span;
  for (const auto& fix : fixes) {
    if (!std::isfinite(fix.stamp_s)) continue;
    if (!span) span = TimeSpan{fix.stamp_s, fix.stamp_s};
    span->first_s = std::min(span->first_s, fix.stamp_s);
    span->last_s = std::max(span->last_s, fix.stamp_s);
  }
  return span;
}

double medianRate_hz(std::vector<double> stamps, double fallback_hz) {
  std::vector<double> steps;
  for (size_t i = 1; i < stamps.size(); ++i)
    if (stamps[i] > stamps[i - 1]) steps.push_back(stamps[i] - stamps[i - 1]);
  if (steps.empty()) return fallback_hz;
  std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
  return 1.0 / steps[steps.size() / 2];
}

geo::ProjectionSpec defaultProjection(const std::vector<nmea::GnssFix>& fixes, std::vector<std::string>& warnings) {
  geo::ProjectionSpec spec;  // local ENU
  for (const auto& fix : fixes) {
    if (!fix.hasPosition()) continue;
    spec.origin.latitude_deg = fix.latitude_deg;
    spec.origin.longitude_deg = fix.longitude_deg;
    const double h = fix.altitudeEllipsoidal_m();
    spec.origin.height_ellipsoidal_m = std::isfinite(h) ? h : (std::isfinite(fix.altitude_msl_m) ? fix.altitude_msl_m : 0.0);
    spec.geoid_separation_m = std::isfinite(fix.geoid_separation_m) ? fix.geoid_separation_m : 0.0;
    return spec;
  }
  warnings.push_back("no GNSS fix with a position: the map frame is a local ENU at latitude 0, longitude 0");
  return spec;
}

// The GNSS log of the pass: the given log as it is, or the position packets' sentences, or nothing.
std::string gnssLogText(const ImportSettings& settings, const std::vector<LidarImportSummary>& lidars,
                        std::string& source) {
  if (settings.gnss_log) {
    source = settings.gnss_log->string();
    return io::readFile(*settings.gnss_log);
  }
  std::string text;
  for (const auto& lidar : lidars) {
    if (lidar.survey.position_nmea.empty()) continue;
    for (const auto& sentence : lidar.survey.position_nmea) text += sentence + "\r\n";
    source = "position packets of " + lidar.name;
    return text;
  }
  source = "none";
  return text;
}

struct LidarPlan {
  LidarImportSummary summary;
  VelodyneCalibration calibration;
  CaptureOptions options;
};

LidarPlan planLidar(const ImportSettings& settings, const LidarRecording& lidar, const std::optional<TimeSpan>& gnss_span) {
  LidarPlan plan;
  auto& s = plan.summary;
  s.name = lidar.name;
  s.model = lidar.model;
  s.survey = surveyVelodyneCapture(lidar.capture, settings.ports);
  if (s.survey.data_packets == 0)
    throw InputError(lidar.capture.string() + ": no Velodyne data packet (UDP to port " +
                     std::to_string(settings.ports.data) + ", 1206 bytes)");
  s.nominal_calibration = !lidar.calibration;
  plan.calibration = lidar.calibration ? readVelodyneCalibration(*lidar.calibration, lidar.model) : nominalCalibration(lidar.model);
  s.clock = resolveClock(settings.clock, s.survey);
  plan.options.ports = settings.ports;
  plan.options.decoder = settings.decoder;
  plan.options.clock = s.clock;
  if (s.clock == LidarClock::kHost) {
    s.clock_reason = settings.clock == LidarClock::kHost ? "host clock (as asked)" : "host clock: no position packet says PPS locked";
    return plan;
  }
  plan.options.hour_reference_s = *hourReference_s(s.survey, gnss_span);
  s.clock_reason = std::string(settings.clock == LidarClock::kGnss ? "UTC (as asked)" : "UTC: PPS locked") +
                   ", hour from " + (s.survey.rmc_stamp_s ? "the position packets' $GPRMC" : gnss_span ? "the capture time within the GNSS log's span" : "the capture time") +
                   " (" + isoUtc(plan.options.hour_reference_s) + ")";
  return plan;
}

void decodeLidar(const LidarRecording& lidar, LidarPlan& plan, const fs::path& pass_dir, const ImportProgress& progress) {
  auto& s = plan.summary;
  const fs::path frames_dir = pass_dir / "lidar" / lidar.name;
  fs::create_directories(frames_dir);
  std::vector<dataset::FrameEntry> frames;
  std::vector<double> complete_stamps;
  double swept_deg = 0.0, swept_s = 0.0;
  const auto on_sweep = [&](Sweep&& sweep) {
    if (!frames.empty() && !(sweep.stamp_s > frames.back().stamp_s)) {
      ++s.skipped_sweeps;  // stamps must increase; a clock jump backwards cannot be placed
      return;
    }
    char file[16];
    std::snprintf(file, sizeof(file), "%06zu.pcd", frames.size());
    io::writeLidarPcd(frames_dir / file, sweep.cloud);
    frames.push_back({frames.size(), sweep.stamp_s, file, sweep.cloud.size()});
    s.points += sweep.cloud.size();
    if (sweep.starts_at_cut) complete_stamps.push_back(sweep.stamp_s);
    swept_deg += sweep.coverage_deg;
    swept_s += sweep.cloud.back().t;
  };
  const std::size_t total = plan.summary.survey.data_packets;
  const auto on_packets = [&](std::size_t done) {
    if (progress) progress(lidar.name, done, total);
  };
  s.capture = decodeVelodyneCapture(lidar.capture, lidar.model, plan.calibration, plan.options, on_sweep, on_packets, kProgressEvery);
  if (progress) progress(lidar.name, total, total);
  dataset::writeFrameIndex(frames_dir / "frames.csv", frames);
  s.frames = frames.size();
  // Rotation rate: from the sweep starts when there are several, else from the azimuth swept per second.
  const double swept_hz = swept_s > 0 ? swept_deg / 360.0 / swept_s : 10.0;
  s.rate_hz = std::round(medianRate_hz(complete_stamps, swept_hz) * 100.0) / 100.0;
}

dataset::PassManifest manifestOf(const ImportSettings& settings, const ImportSummary& summary,
                                 const geo::ProjectionSpec& projection) {
  dataset::PassManifest m;
  m.scenario = "recorded";
  m.pass = settings.output.filename().string();
  m.direction = settings.direction;
  m.start_stamp_s = summary.start_stamp_s;
  m.end_stamp_s = summary.end_stamp_s;
  m.start_utc = isoUtc(summary.start_stamp_s);
  m.water_level_m = settings.water_level_m;
  m.projection = projection;
  for (size_t i = 0; i < settings.lidars.size(); ++i) {
    dataset::LidarEntry entry;
    entry.name = settings.lidars[i].name;
    entry.model = std::string(toString(settings.lidars[i].model));
    entry.rate_hz = summary.lidars[i].rate_hz;
    entry.T_body_sensor = settings.lidars[i].T_body_sensor;
    entry.frames_dir = "lidar/" + entry.name;
    m.lidars.push_back(entry);
  }
  m.gnss.T_body_antenna = settings.T_body_antenna;
  std::vector<double> stamps;
  for (const auto& fix : summary.gnss_fixes)
    if (std::isfinite(fix.stamp_s)) stamps.push_back(fix.stamp_s);
  m.gnss.rate_hz = std::round(medianRate_hz(stamps, 1.0) * 100.0) / 100.0;
  m.gnss.log = "gnss/gnss.nmea";
  return m;
}

void timeSpans(ImportSummary& summary) {
  double first = std::numeric_limits<double>::infinity(), last = -first;
  double lidar_first = first, lidar_last = last;
  for (const auto& lidar : summary.lidars) {
    if (!lidar.capture.first_stamp_s) continue;
    lidar_first = std::min(lidar_first, *lidar.capture.first_stamp_s);
    lidar_last = std::max(lidar_last, *lidar.capture.last_stamp_s);
  }
  first = lidar_first;
  last = lidar_last;
  const auto gnss = stampSpan(summary.gnss_fixes);
  if (gnss) {
    first = std::min(first, gnss->first_s);
    last = std::max(last, gnss->last_s);
    summary.overlap_s = std::max(0.0, std::min(lidar_last, gnss->last_s) - std::max(lidar_first, gnss->first_s));
    if (summary.overlap_s <= 0.0 && std::isfinite(lidar_first))
      summary.warnings.push_back("LiDAR (" + isoUtc(lidar_first) + " .. " + isoUtc(lidar_last) + ") and GNSS (" +
                                 isoUtc(gnss->first_s) + " .. " + isoUtc(gnss->last_s) +
                                 ") do not overlap: check --lidar-clock and the log");
  }
  summary.start_stamp_s = std::isfinite(first) ? first : 0.0;
  summary.end_stamp_s = std::isfinite(last) ? last : summary.start_stamp_s;
}

}  // namespace

std::string isoUtc(double stamp_s) {
  if (!std::isfinite(stamp_s)) return "";
  const auto whole = static_cast<std::time_t>(std::floor(stamp_s));
  const int millis = static_cast<int>(std::round((stamp_s - static_cast<double>(whole)) * 1000.0));
  std::tm civil{};
  const std::time_t shown = whole + (millis == 1000 ? 1 : 0);
  gmtime_r(&shown, &civil);
  char text[64];
  std::snprintf(text, sizeof(text), "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", civil.tm_year + 1900, civil.tm_mon + 1,
                civil.tm_mday, civil.tm_hour, civil.tm_min, civil.tm_sec, millis % 1000);
  return text;
}

ImportSummary importRecording(const ImportSettings& settings, const ImportProgress& progress) {
  checkInputs(settings);
  ImportSummary summary;
  nmea::NmeaParser parser;
  if (settings.gnss_log) {
    summary.gnss_fixes = nmea::readNmeaLog(*settings.gnss_log, parser);
    summary.gnss_stats = parser.stats();
  }
  const auto gnss_span = stampSpan(summary.gnss_fixes);
  std::vector<LidarPlan> plans;
  for (const auto& lidar : settings.lidars) plans.push_back(planLidar(settings, lidar, gnss_span));

  const fs::path partial = settings.output.parent_path() /
                           (settings.output.filename().string() + ".partial-" + std::to_string(::getpid()));
  fs::remove_all(partial);
  try {
    fs::create_directories(partial / "gnss");
    for (size_t i = 0; i < plans.size(); ++i) {
      decodeLidar(settings.lidars[i], plans[i], partial, progress);
      summary.lidars.push_back(plans[i].summary);
    }
    const std::string log = gnssLogText(settings, summary.lidars, summary.gnss_source);
    io::writeFileAtomically(partial / "gnss" / "gnss.nmea", log);
    if (!settings.gnss_log && !log.empty()) {
      nmea::NmeaParser packets_parser;
      summary.gnss_fixes = nmea::readNmeaLog(partial / "gnss" / "gnss.nmea", packets_parser);
      summary.gnss_stats = packets_parser.stats();
    }
    if (log.empty()) summary.warnings.push_back("no GNSS data: gnss/gnss.nmea is empty");
    timeSpans(summary);
    const geo::ProjectionSpec projection =
        settings.projection ? *settings.projection : defaultProjection(summary.gnss_fixes, summary.warnings);
    dataset::writeManifest(partial / "manifest.json", manifestOf(settings, summary, projection));
    dataset::PassDataset::open(partial);  // the reader's checks, before the folder gets its final name
    fs::remove_all(settings.output);
    fs::rename(partial, settings.output);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(partial, ignored);
    throw;
  }
  for (const auto& lidar : summary.lidars) {
    if (lidar.skipped_sweeps > 0)
      summary.warnings.push_back(lidar.name + ": " + std::to_string(lidar.skipped_sweeps) +
                                 " sweeps skipped: their stamps went back in time");
    if (lidar.capture.pcap.file_truncated)
      summary.warnings.push_back(lidar.name + ": the capture is truncated (" + lidar.capture.pcap.file_error +
                                 "); everything before the cut was imported");
    if (lidar.capture.decoder.product_mismatch > 0)
      summary.warnings.push_back(lidar.name + ": " + std::to_string(lidar.capture.decoder.product_mismatch) +
                                 " packets report another product id than a " + std::string(toString(lidar.model)) +
                                 " (early VLP-16 firmware reports the HDL-32E's)");
  }
  summary.folder = settings.output;
  return summary;
}

}  // namespace rivermap::sensors
