#pragma once
// The colour scale of horizontal error: dark blue (small) through teal, green and yellow to red (large),
// readable on white and ordered in lightness up to yellow so that small and large errors never look alike.
namespace rivermap::eval {

struct Rgb {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
};

/// `fraction` in [0, 1] of the scale; clamped outside.
Rgb errorColour(double fraction);

}  // namespace rivermap::eval
