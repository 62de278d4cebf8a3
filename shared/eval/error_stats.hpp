#pragma once
// Summary statistics of a set of non-negative errors. All values share the unit of the inputs; the fields of
// an empty set are NaN so that a missing section cannot be mistaken for a perfect one.
#include <cstddef>
#include <limits>
#include <vector>

namespace rivermap::eval {

struct ErrorStats {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  std::size_t count = 0;
  double rmse = kNaN;
  double mean = kNaN;
  double median = kNaN;  ///< mean of the two middle values for an even count
  double max = kNaN;
};

ErrorStats summarizeErrors(std::vector<double> errors);

}  // namespace rivermap::eval
