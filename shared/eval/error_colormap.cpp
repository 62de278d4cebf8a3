#include "shared/eval/error_colormap.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace rivermap::eval {

namespace {

// Hand-picked stops, equally spaced along the scale.
constexpr std::array<Rgb, 5> kStops = {{{0.15, 0.10, 0.55},
                                        {0.10, 0.50, 0.65},
                                        {0.30, 0.75, 0.30},
                                        {0.95, 0.85, 0.15},
                                        {0.85, 0.10, 0.10}}};

}  // namespace

Rgb errorColour(double fraction) {
  if (!std::isfinite(fraction)) fraction = 0.0;
  const double position = std::clamp(fraction, 0.0, 1.0) * static_cast<double>(kStops.size() - 1);
  const auto lower = std::min(static_cast<std::size_t>(position), kStops.size() - 2);
  const double t = position - static_cast<double>(lower);
  const Rgb& a = kStops[lower];
  const Rgb& b = kStops[lower + 1];
  return {a.r + t * (b.r - a.r), a.g + t * (b.g - a.g), a.b + t * (b.b - a.b)};
}

}  // namespace rivermap::eval
