#include "spot_io/stats.h"

#include <cmath>

#include <gtest/gtest.h>

namespace spot_io {
namespace {

TEST(Stats, QuantileInterpolatesBetweenOrderStatistics) {
  const std::vector<double> v{4.0, 1.0, 3.0, 2.0};  // sorted 1 2 3 4
  EXPECT_DOUBLE_EQ(Quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.95), 3.85);  // position 2.85: 3 + 0.85
  EXPECT_DOUBLE_EQ(Median({5.0, 1.0, 3.0}), 3.0);
  EXPECT_DOUBLE_EQ(Median({7.0}), 7.0);
}

TEST(Stats, NothingToSummarizeIsNaN) {
  EXPECT_TRUE(std::isnan(Median({})));
  EXPECT_TRUE(std::isnan(Quantile({1.0, 2.0}, 1.5)));
  EXPECT_TRUE(std::isnan(Quantile({1.0, 2.0}, NAN)));
}

}  // namespace
}  // namespace spot_io
