#include "ssf/evaluation/statistics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace ssf::evaluation {
namespace {

TEST(Statistics, MatchesHandComputedValues) {
  // {1, 2, 3, 4}: sse 30, rmse sqrt(7.5), mean 2.5, median (2+3)/2, population std sqrt(1.25).
  const ErrorStatistics s = computeStatistics({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.sse, 30.0);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
}

TEST(Statistics, OddCountMedianIsTheMiddleValue) {
  EXPECT_DOUBLE_EQ(computeStatistics({5.0, 1.0, 2.0}).median, 2.0);
}

TEST(Statistics, EmptySeriesIsAllZero) {
  const ErrorStatistics s = computeStatistics({});
  EXPECT_EQ(s.count, 0u);
  EXPECT_EQ(s.rmse, 0.0);
}

}  // namespace
}  // namespace ssf::evaluation
