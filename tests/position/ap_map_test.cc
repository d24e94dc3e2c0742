#include "apmap/position/ap_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace apmap::position {
namespace {

MapAp Ap(const std::string& bssid, double x, double y, double c = NAN, double n = NAN) {
  MapAp a;
  a.bssid = bssid;
  a.x_m = x;
  a.y_m = y;
  a.c_dbm = c;
  a.n = n;
  return a;
}

// Five usable fits: their medians become the default of the unfitted AP; a fit on the n bound
// counts as unfitted.
TEST(ApMap, UnfittedApsGetTheMapsMedianFit) {
  std::vector<MapAp> rows = {Ap("a", 0, 0, -30, 2.0), Ap("b", 1, 0, -40, 3.0),
                             Ap("c", 2, 0, -35, 2.5), Ap("d", 3, 0, -45, 3.5),
                             Ap("e", 4, 0, -50, 4.0), Ap("f", 5, 0),
                             Ap("g", 6, 0, -20, 6.0)};
  const ApMap map(rows);
  EXPECT_EQ(map.fitted_count(), 5u);
  EXPECT_DOUBLE_EQ(map.default_c_dbm(), -40.0);
  EXPECT_DOUBLE_EQ(map.default_n(), 3.0);
  EXPECT_FALSE(map.ap(*map.Find("f")).fitted);
  EXPECT_DOUBLE_EQ(map.ap(*map.Find("f")).c_dbm, -40.0);
  EXPECT_FALSE(map.ap(*map.Find("g")).fitted);
  EXPECT_TRUE(map.ap(*map.Find("a")).fitted);
  EXPECT_DOUBLE_EQ(map.ap(*map.Find("a")).n, 2.0);
}

TEST(ApMap, FewFitsFallBackToTheThesisConstants) {
  const ApMap map({Ap("a", 0, 0, -30, 2.0), Ap("b", 1, 0)});
  EXPECT_DOUBLE_EQ(map.default_c_dbm(), -30.0);
  EXPECT_DOUBLE_EQ(map.default_n(), 3.75);
}

// r95 = 2.448 σ for a 2-D Gaussian; no r95 takes the default.
TEST(ApMap, PositionSigmaFromR95) {
  MapAp a = Ap("a", 0, 0);
  a.r95_m = 4.8955;
  const ApMap map({a, Ap("b", 1, 1)});
  EXPECT_NEAR(map.ap(0).sigma_pos_m, 2.0, 1e-4);
  EXPECT_NEAR(map.ap(1).sigma_pos_m, 15.0 / 2.4477, 1e-3);
}

TEST(ApMap, BssidsAtOnePlaceAndFloorFormOneSite) {
  MapAp up = Ap("c", 5, 5);
  up.has_floor = true;
  up.floor = 2;
  const ApMap map({Ap("a", 5, 5), Ap("b", 5, 5), up, Ap("d", 6, 5)});
  EXPECT_EQ(map.site_count(), 3u);
  EXPECT_EQ(map.ap(0).site, map.ap(1).site);
  EXPECT_NE(map.ap(0).site, map.ap(2).site);
  EXPECT_EQ(map.site_members(map.ap(0).site).size(), 2u);
  EXPECT_EQ(map.floors(), std::vector<int>{2});
  EXPECT_FALSE(map.Find("zz").has_value());
}

TEST(ApMap, RejectsBadRows) {
  EXPECT_THROW(ApMap({Ap("a", 0, 0), Ap("a", 1, 1)}), std::invalid_argument);
  EXPECT_THROW(ApMap({Ap("a", NAN, 0)}), std::invalid_argument);
  MapAp bad = Ap("a", 0, 0);
  bad.r95_m = -1.0;
  EXPECT_THROW(ApMap({bad}), std::invalid_argument);
}

}  // namespace
}  // namespace apmap::position
