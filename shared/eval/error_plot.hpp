#pragma once
// One PNG per evaluation: left, a top view of the estimated path coloured by horizontal error over the GT path
// in grey; right, horizontal and vertical error against time over the GNSS solution kind.
#include <filesystem>

#include "shared/core/trajectory.hpp"
#include "shared/eval/evaluation.hpp"
#include "shared/eval/gnss_timeline.hpp"

namespace rivermap::eval {

struct PlotSize {
  int width_px = 1600;
  int height_px = 720;
};

/// Writes the PNG atomically; `gnss` may be empty (no shading). Throws std::runtime_error naming the file when
/// it cannot be written.
void writeErrorPlot(const std::filesystem::path& path, const Trajectory& gt, const EvaluationReport& report,
                    const GnssTimeline& gnss, PlotSize size = {});

}  // namespace rivermap::eval
