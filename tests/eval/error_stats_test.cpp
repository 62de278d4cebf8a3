#include "shared/eval/error_stats.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rivermap::eval {
namespace {

TEST(ErrorStats, EvenCountTakesMeanOfMiddleValues) {
  const ErrorStats stats = summarizeErrors({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(stats.count, 4u);
  EXPECT_DOUBLE_EQ(stats.rmse, std::sqrt(30.0 / 4.0));
  EXPECT_DOUBLE_EQ(stats.mean, 2.5);
  EXPECT_DOUBLE_EQ(stats.median, 2.5);
  EXPECT_DOUBLE_EQ(stats.max, 4.0);
}

TEST(ErrorStats, OddCountTakesMiddleValue) {
  const ErrorStats stats = summarizeErrors({5.0, 0.0, 1.0});
  EXPECT_DOUBLE_EQ(stats.median, 1.0);
  EXPECT_DOUBLE_EQ(stats.max, 5.0);
}

TEST(ErrorStats, EmptySetIsNaNNotZero) {
  const ErrorStats stats = summarizeErrors({});
  EXPECT_EQ(stats.count, 0u);
  EXPECT_TRUE(std::isnan(stats.rmse));
  EXPECT_TRUE(std::isnan(stats.mean));
  EXPECT_TRUE(std::isnan(stats.median));
  EXPECT_TRUE(std::isnan(stats.max));
}

}  // namespace
}  // namespace rivermap::eval
