#include "shared/eval/error_stats.hpp"

#include <algorithm>
#include <cmath>

namespace rivermap::eval {

namespace {

double medianOf(std::vector<double>& values) {
  const std::size_t half = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(half), values.end());
  const double upper = values[half];
  if (values.size() % 2 == 1) return upper;
  // The lower middle value is the largest of the elements nth_element left before `half`.
  const double lower = *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(half));
  return 0.5 * (lower + upper);
}

}  // namespace

ErrorStats summarizeErrors(std::vector<double> errors) {
  ErrorStats stats;
  stats.count = errors.size();
  if (errors.empty()) return stats;
  double sum = 0.0;
  double sum_of_squares = 0.0;
  double max = 0.0;
  for (const double e : errors) {
    sum += e;
    sum_of_squares += e * e;
    max = std::max(max, e);
  }
  const auto n = static_cast<double>(errors.size());
  stats.rmse = std::sqrt(sum_of_squares / n);
  stats.mean = sum / n;
  stats.max = max;
  stats.median = medianOf(errors);
  return stats;
}

}  // namespace rivermap::eval
