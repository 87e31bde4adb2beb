// The median of dtmpc's reports (dtmpc/core/percentile.h): the middle value, the mean of the two
// middle ones, NaN without values, and finite_values() for studies with failed runs.

#include "dtmpc/core/percentile.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace dtmpc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Median, IsTheMiddleOfTheSortedValues) {
  EXPECT_EQ(median({7.0}), 7.0);
  EXPECT_EQ(median({5.0, -1.0, 3.0}), 3.0);
  EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);    // the mean of 2 and 3
  EXPECT_EQ(median({1.0, 1.0, 1.0, 100.0}), 1.0);  // not the mean of the values
  EXPECT_EQ(median({-kInf, 2.0, kInf}), 2.0);      // infinities sort to the ends
}

TEST(Median, AgreesWithThePercentileAtOneHalf) {
  const std::vector<double> odd = {0.3, 9.1, -2.5, 4.0, 4.0};
  const std::vector<double> even = {0.25, 9.5, -2.5, 4.0};
  EXPECT_EQ(median(odd), percentile(odd, 0.5));
  EXPECT_DOUBLE_EQ(median(even), percentile(even, 0.5));
}

TEST(Median, OfNoValuesIsNaNWhereThePercentileIsZero) {
  EXPECT_TRUE(std::isnan(median({})));
  EXPECT_EQ(percentile({}, 0.5), 0.0);
}

TEST(Median, OfTheFiniteValuesSkipsMissingOnes) {
  const std::vector<double> runs = {kNaN, 3.0, kInf, 1.0, -kInf, 2.0, kNaN};
  EXPECT_EQ(finite_values(runs), (std::vector<double>{3.0, 1.0, 2.0}));
  EXPECT_EQ(median(finite_values(runs)), 2.0);
  EXPECT_TRUE(std::isnan(median(finite_values({kNaN, kInf}))));
}

}  // namespace
}  // namespace dtmpc
