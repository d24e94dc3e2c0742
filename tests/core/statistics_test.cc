#include "apmap/core/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace apmap {
namespace {

// Known answers of numpy.quantile(values, p) (default method "linear").
TEST(Quantile, MatchesNumpyLinear) {
  EXPECT_DOUBLE_EQ(Quantile({3, 1, 2, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}, 0.9), 10.0);
  EXPECT_DOUBLE_EQ(Quantile({1, 2}, 0.9), 1.9);
  EXPECT_DOUBLE_EQ(Quantile({5}, 0.9), 5.0);
  EXPECT_DOUBLE_EQ(Quantile({4, 1, 3}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile({4, 1, 3}, 1.0), 4.0);
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
}

}  // namespace
}  // namespace apmap
