// The one statistics helper (common/statistics.h): its conventions, stated
// in the header, on samples whose answers are known by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/statistics.h"

namespace lmsckf {
namespace {

TEST(Statistics, MedianOfAnEvenCountIsTheMeanOfTheTwoMiddleValues) {
  EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_EQ(median({5.0, 1.0, 3.0}), 3.0);
  EXPECT_EQ(median({7.0}), 7.0);
  EXPECT_EQ(median({2.0, 2.0, 9.0, 9.0}), 5.5);
}

TEST(Statistics, UpperMedianIsAlwaysASampleValue) {
  EXPECT_EQ(upperMedian({4.0, 1.0, 3.0, 2.0}), 3.0);
  EXPECT_EQ(upperMedian({5.0, 1.0, 3.0}), 3.0);
  EXPECT_EQ(upperMedian({-1.0, 8.0}), 8.0);
}

TEST(Statistics, PercentileIsTheNearestRank) {
  const std::vector<double> v{15, 20, 35, 40, 50};  // the textbook example of the nearest-rank method
  EXPECT_EQ(percentile(v, 5), 15.0);
  EXPECT_EQ(percentile(v, 30), 20.0);
  EXPECT_EQ(percentile(v, 40), 20.0);
  EXPECT_EQ(percentile(v, 50), 35.0);
  EXPECT_EQ(percentile(v, 100), 50.0);
  EXPECT_EQ(percentile(v, 0), 15.0);
  EXPECT_EQ(percentile(v, 250), 50.0);  // clamped
  std::vector<double> hundred;
  for (int k = 100; k >= 1; --k) hundred.push_back(k);
  EXPECT_EQ(percentile(hundred, 99), 99.0);
  EXPECT_EQ(percentile(hundred, 99.5), 100.0);
}

TEST(Statistics, AnEmptySampleHasNoValue) {
  EXPECT_FALSE(median({}).has_value());
  EXPECT_FALSE(upperMedian({}).has_value());
  EXPECT_FALSE(percentile({}, 50).has_value());
  EXPECT_EQ(median({}).value_or(-1.0), -1.0);
}

}  // namespace
}  // namespace lmsckf
