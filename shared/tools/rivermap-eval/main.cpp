// rivermap-eval: how far an estimated trajectory is from ground truth, overall and per river section.
#include <CLI/CLI.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>

#include "shared/core/input_error.hpp"
#include "shared/eval/error_plot.hpp"
#include "shared/eval/evaluation.hpp"
#include "shared/eval/report_json.hpp"
#include "shared/eval/report_table.hpp"
#include "shared/io/section_labels_csv.hpp"
#include "shared/io/tum_trajectory.hpp"
#include "shared/nmea/nmea_log.hpp"

namespace {

namespace eval = rivermap::eval;
using std::filesystem::path;

struct Options {
  path gt;
  path est;
  path labels;
  path gnss;
  std::string align = "none";
  path json;
  path png;
};

constexpr const char* kDescription =
    "Compares an estimated trajectory with ground truth, both TUM files in the map frame, and prints one row\n"
    "per river section.\n"
    "\n"
    "Each estimated pose is paired with ground truth at its own time (GT interpolated: linear position, slerp\n"
    "rotation). Poses before or after the GT, or inside a GT gap of 0.25 s or more, are counted as unmatched.\n"
    "An estimate with no pose inside the GT span is an error.";

constexpr const char* kFooter =
    "\nWhat the numbers mean (all errors in metres unless marked deg):\n"
    "  ATE h     absolute trajectory error, horizontal: |xy(p_est - p_gt)| per pose; RMSE, mean, median, max\n"
    "  ATE v     absolute trajectory error, vertical: |z(p_est - p_gt)| per pose\n"
    "  RPE 10m   relative pose error over 10 m of GT path: for each pose i and the first pose j at which the\n"
    "  RPE 100m  GT path length from i reaches 10 m (100 m), the horizontal norm of the translation of\n"
    "            (T_gt_i^-1 T_gt_j)^-1 (T_est_i^-1 T_est_j); it measures drift, not offset. The JSON adds\n"
    "            its 3D norm and its rotation angle (deg).\n"
    "  count     matched poses in the section\n"
    "Sections (with --labels): all, open_sky, short_cover, long_cover by the label in force at a pose's\n"
    "time; monotonous_wall holds the poses whose label has the flag set, so it overlaps the others.\n"
    "A relative-error pair belongs to the section of its first pose.\n"
    "Exit status: 0 on success, 1 for bad input (the message names the file), 2 for a bad command line.";

void addOptions(CLI::App& app, Options& options) {
  app.add_option("--gt", options.gt, "ground-truth trajectory, TUM format (t x y z qx qy qz qw per line)")
      ->required();
  app.add_option("--est", options.est, "estimated trajectory to judge, TUM format, same map frame as --gt")
      ->required();
  app.add_option("--labels", options.labels,
                 "section labels CSV (stamp_s,cover,monotonous_wall) from the simulator; adds one row per "
                 "section to the report");
  app.add_option("--gnss", options.gnss,
                 "NMEA log of the run; shades the error-over-time plot by GNSS solution kind (needs --png)");
  app.add_option("--align", options.align,
                 "none: compare in the shared map frame (default); se3: first move the estimate by the rigid "
                 "transform that best fits it onto GT (Umeyama), as conventional SLAM ATE does")
      ->check(CLI::IsMember({"none", "se3"}));
  app.add_option("--json", options.json, "also write the full report as JSON (units in the key names)");
  app.add_option("--png", options.png,
                 "also write a plot: top view coloured by horizontal error, and error against time");
}

rivermap::Trajectory readTrajectory(const path& file) {
  rivermap::Trajectory trajectory = rivermap::io::readTum(file);
  if (trajectory.empty()) throw rivermap::InputError(file.string() + ": no poses");
  return trajectory;
}

eval::GnssTimeline readGnssTimeline(const path& file) {
  eval::GnssTimeline timeline;
  for (const auto& fix : rivermap::nmea::readNmeaLog(file))
    if (std::isfinite(fix.stamp_s)) timeline.push_back({fix.stamp_s, fix.kind});
  if (timeline.empty()) throw rivermap::InputError(file.string() + ": no GNSS epoch with a date and time");
  return timeline;
}

eval::EvaluationReport evaluateFiles(const Options& options, const rivermap::Trajectory& gt,
                                     const rivermap::Trajectory& est) {
  std::vector<rivermap::SectionLabel> labels;
  if (!options.labels.empty()) {
    labels = rivermap::io::readSectionLabels(options.labels);
    if (labels.empty()) throw rivermap::InputError(options.labels.string() + ": no labels");
  }
  eval::EvaluationOptions evaluation;
  evaluation.alignment = *eval::parseAlignment(options.align);  // CLI11 has checked the spelling
  try {
    return eval::evaluate(gt, est, labels, evaluation);
  } catch (const rivermap::InputError& error) {
    throw rivermap::InputError(options.est.string() + " against " + options.gt.string() + ": " + error.what());
  }
}

int run(const Options& options) {
  const rivermap::Trajectory gt = readTrajectory(options.gt);
  const rivermap::Trajectory est = readTrajectory(options.est);
  // Read every input before writing anything, so a bad log does not leave half the outputs behind.
  const eval::GnssTimeline gnss = options.gnss.empty() ? eval::GnssTimeline{} : readGnssTimeline(options.gnss);
  const eval::EvaluationReport report = evaluateFiles(options, gt, est);
  std::cout << eval::formatReportTable(report);
  if (!options.json.empty()) eval::writeReportJson(options.json, report);
  if (!options.png.empty()) eval::writeErrorPlot(options.png, gt, report, gnss);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(kDescription, "rivermap-eval");
  app.footer(kFooter);
  Options options;
  addOptions(app, options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int status = app.exit(error);  // prints help or the usage error
    return status == 0 ? 0 : 2;
  }
  try {
    return run(options);
  } catch (const rivermap::InputError& error) {
    std::cerr << "rivermap-eval: error: " << error.what() << "\n";
    return 1;
  } catch (const std::exception& error) {
    std::cerr << "rivermap-eval: error: " << error.what() << "\n";
    return 1;
  }
}
