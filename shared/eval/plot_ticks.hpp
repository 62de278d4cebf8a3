#pragma once
// Axis ticks at round values (1, 2 or 5 times a power of ten), and their labels with just enough decimals.
#include <string>
#include <vector>

namespace rivermap::eval {

struct AxisTicks {
  std::vector<double> values;
  double step = 1.0;
};

/// About `target_count` ticks covering [low, high]; a degenerate range is widened to 1 unit.
AxisTicks niceTicks(double low, double high, int target_count);

/// `value` with as many decimals as `step` needs ("0.05", "120").
std::string formatTick(double value, double step);

}  // namespace rivermap::eval
