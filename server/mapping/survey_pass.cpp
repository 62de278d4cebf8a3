#include "server/mapping/survey_pass.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "shared/core/input_error.hpp"
#include "shared/eval/pose_interpolation.hpp"
#include "shared/io/tum_trajectory.hpp"
#include "shared/nmea/nmea_log.hpp"
#include "shared/registration/water_plane.hpp"

namespace rivermap::mapping {

namespace {

// As rivermap-eval: interpolating across a longer gap would invent a path the boat may not have taken.
constexpr double kMaxPoseGap_s = 0.25;
// Fewer covered sweeps than this share means the wrong trajectory (another pass's, or a run cut short).
constexpr double kMinCoverage = 0.5;

std::string span(double begin_s, double end_s) {
  char text[96];
  std::snprintf(text, sizeof text, "[%.3f, %.3f] s", begin_s, end_s);
  return text;
}

map::GnssQuality gnssQuality(const std::filesystem::path& log) {
  map::GnssQuality quality;
  for (const auto& fix : nmea::readNmeaLog(log)) {
    ++quality.epochs;
    switch (fix.kind) {
      case nmea::SolutionKind::kRtkFixed: quality.fixed += 1.0; break;
      case nmea::SolutionKind::kRtkFloat: quality.float_ += 1.0; break;
      case nmea::SolutionKind::kNone: quality.none += 1.0; break;
      default: quality.other += 1.0; break;
    }
  }
  if (quality.epochs > 0) {
    const double n = static_cast<double>(quality.epochs);
    quality.fixed /= n, quality.float_ /= n, quality.other /= n, quality.none /= n;
  }
  return quality;
}

/// The water level from about `wanted` sweeps spread over the pass: each searched for the water plane from the
/// trajectory's attitude and the mounting's height; the water lies the plane's height below the LiDAR.
std::optional<registration::WaterLevel> measureWaterLevel(const dataset::PassDataset& dataset, const std::string& lidar,
                                                          const std::vector<SweepPoses>& sweeps, std::size_t wanted = 150) {
  if (sweeps.empty()) return std::nullopt;
  const double mounting_height_m = dataset.manifest().lidar(lidar).T_body_sensor.translation().z();
  registration::WaterPlaneFinder finder;
  io::LidarCloud cloud;
  std::vector<Eigen::Vector3d> points;
  std::vector<registration::WaterLevelSample> samples;
  const std::size_t step = std::max<std::size_t>(1, sweeps.size() / wanted);
  for (std::size_t i = 0; i < sweeps.size(); i += step) {
    const Eigen::Isometry3d& T = sweeps[i].T_map_lidar_start;
    dataset.loadFrame(lidar, sweeps[i].frame, cloud);
    points.clear();
    for (const io::LidarPoint& p : cloud)
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) points.emplace_back(p.x, p.y, p.z);
    if (const auto plane = finder.find(points, T.linear().transpose() * Eigen::Vector3d::UnitZ(), mounting_height_m))
      samples.push_back({sweeps[i].stamp_s, T.translation().z() - plane->height_m});
  }
  return registration::estimateWaterLevel(std::move(samples));
}

}  // namespace

PassInput parsePassSpec(const std::string& spec, const std::string& default_trajectory) {
  const std::size_t colon = spec.rfind(':');
  PassInput input;
  if (colon == std::string::npos) {
    input.folder = spec;
    input.trajectory = default_trajectory;
  } else {
    input.folder = spec.substr(0, colon);
    input.trajectory = spec.substr(colon + 1);
  }
  if (input.folder.empty()) throw InputError("--pass '" + spec + "': no pass folder before ':'");
  if (input.trajectory.empty())
    throw InputError("--pass '" + spec + "': no trajectory; give DIR:TRAJ.tum (T_map_lidar, e.g. from rivermap-odometry "
                     "--adjusted), DIR:ground-truth, or --trajectory ground-truth");
  return input;
}

SurveyPass::SurveyPass(dataset::PassDataset dataset, std::string lidar, std::string trajectory_name)
    : dataset_(std::move(dataset)), lidar_(std::move(lidar)), trajectory_name_(std::move(trajectory_name)) {}

SurveyPass SurveyPass::open(const PassInput& input, const std::string& lidar) {
  if (!std::filesystem::is_directory(input.folder))
    throw InputError(input.folder.string() + ": no such pass folder");
  dataset::PassDataset dataset = dataset::PassDataset::open(input.folder);
  if (dataset.manifest().lidars.empty()) throw InputError((input.folder / "manifest.json").string() + ": the pass has no LiDAR");
  const std::string name = lidar.empty() ? dataset.manifest().lidars.front().name : lidar;
  const double rate_hz = dataset.manifest().lidar(name).rate_hz;  // throws naming the LiDAR when the pass has no such one
  const bool ground_truth = input.trajectory == kGroundTruthTrajectory;
  const std::filesystem::path trajectory_file =
      ground_truth ? std::filesystem::path() : std::filesystem::weakly_canonical(std::filesystem::absolute(input.trajectory));
  SurveyPass pass(std::move(dataset), name, ground_truth ? std::string(kGroundTruthTrajectory) : trajectory_file.string());
  pass.sweep_duration_s_ = 1.0 / rate_hz;
  const auto& manifest = pass.dataset_.manifest();

  const Trajectory trajectory = ground_truth ? pass.dataset_.lidarGroundTruth(name) : io::readTum(trajectory_file);
  const std::string what = ground_truth ? (input.folder.string() + ": ground truth of " + name) : trajectory_file.string();
  if (trajectory.empty()) throw InputError(what + ": no poses");

  const auto& frames = pass.dataset_.frames(name);
  pass.sweep_count_ = frames.size();
  for (const auto& frame : frames) {
    const auto start = eval::interpolatePose(trajectory, frame.stamp_s, kMaxPoseGap_s);
    const auto end = eval::interpolatePose(trajectory, frame.stamp_s + pass.sweep_duration_s_, kMaxPoseGap_s);
    if (start && end) pass.sweeps_.push_back({frame.index, frame.stamp_s, *start, *end});
  }
  if (frames.empty()) throw InputError(input.folder.string() + ": LiDAR " + name + " has no sweeps");
  if (static_cast<double>(pass.sweeps_.size()) < kMinCoverage * static_cast<double>(frames.size()))
    throw InputError(what + ": covers " + std::to_string(pass.sweeps_.size()) + " of the " + std::to_string(frames.size()) +
                     " sweeps of pass '" + manifest.pass + "' (" + input.folder.string() + "); the trajectory spans " +
                     span(trajectory.front().stamp_s, trajectory.back().stamp_s) + ", the sweeps " +
                     span(frames.front().stamp_s, frames.back().stamp_s) + ". Is it this pass's trajectory of " + name + "?");
  pass.measured_water_ = measureWaterLevel(pass.dataset_, name, pass.sweeps_);
  return pass;
}

map::PassProvenance SurveyPass::provenance() const {
  const auto& m = dataset_.manifest();
  map::PassProvenance p;
  p.folder = std::filesystem::weakly_canonical(std::filesystem::absolute(dataset_.folder())).string();
  p.scenario = m.scenario;
  p.pass = m.pass;
  p.start_utc = m.start_utc;
  p.water_level_m = waterLevel_m();
  p.gauge_water_level_m = gaugeWaterLevel_m();
  p.water_level_source = registration::chooseWaterLevel(gaugeWaterLevel_m(), measured_water_).measured ? "measured" : "gauge";
  if (measured_water_) p.measured_water_level_m = measured_water_->level_m;
  p.trajectory = trajectory_name_;
  p.sweeps_total = sweep_count_;
  p.sweeps_used = sweeps_.size();
  p.gnss = gnssQuality(dataset_.resolve(m.gnss.log));
  return p;
}

}  // namespace rivermap::mapping
