#include "shared/eval/plot_ticks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rivermap::eval {

namespace {

double niceStep(double raw_step) {
  const double power = std::pow(10.0, std::floor(std::log10(raw_step)));
  const double fraction = raw_step / power;
  if (fraction <= 1.0) return power;
  if (fraction <= 2.0) return 2.0 * power;
  if (fraction <= 5.0) return 5.0 * power;
  return 10.0 * power;
}

}  // namespace

AxisTicks niceTicks(double low, double high, int target_count) {
  if (!(high > low)) {
    low -= 0.5;
    high += 0.5;
  }
  AxisTicks ticks;
  ticks.step = niceStep((high - low) / std::max(1, target_count));
  // A tolerance of a millionth of a step keeps ticks that land on the ends despite rounding.
  const double epsilon = 1e-6 * ticks.step;
  for (double k = std::ceil((low - epsilon) / ticks.step); k * ticks.step <= high + epsilon; k += 1.0)
    ticks.values.push_back(k * ticks.step);
  return ticks;
}

std::string formatTick(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  if (std::abs(value) < 0.5 * step) value = 0.0;  // no "-0.0"
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

}  // namespace rivermap::eval
