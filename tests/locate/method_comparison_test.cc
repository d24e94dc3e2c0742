// Method comparison and pooling of `apmap eval` (locate/method_comparison.h) on hand-made
// errors with known pooled numbers, and CompareMethods on a tiny scene whose strongest-reading
// answer is known exactly. Only the two baselines are named; the other methods are taken from
// AllMethods() (the list changes as methods are added).
#include "apmap/locate/method_comparison.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace apmap::locate {
namespace {

// A method that is not a baseline (the first in AllMethods()).
Method Candidate() {
  for (Method m : AllMethods()) {
    if (!IsBaseline(m)) return m;
  }
  ADD_FAILURE() << "no method besides the baselines";
  return Method::kStrongest;
}

// Truth k at (0, 10 k); its estimate errors[k] m east of it (NaN error: no estimate), with
// r95 = r95[k] (NaN: none).
MethodScore Score(Method method, const std::vector<double>& errors,
                  const std::vector<double>& r95 = {}) {
  std::vector<KnownAp> truth;
  std::vector<EstimatedAp> estimates;
  for (std::size_t k = 0; k < errors.size(); ++k) {
    const std::string bssid = "02:00:00:00:00:0" + std::to_string(k);
    const double y = 10.0 * static_cast<double>(k);
    truth.push_back({bssid, 0.0, y});
    if (std::isfinite(errors[k])) {
      estimates.push_back(
          {bssid, errors[k], y, kNoValue, kNoValue, k < r95.size() ? r95[k] : kNoValue});
    }
  }
  MethodScore s;
  s.method = method;
  s.evaluation = EvaluateAps(estimates, truth);
  s.median_r95_m = MedianR95(s.evaluation);
  return s;
}

SetScores Set(std::string name, bool simulation, std::vector<MethodScore> scores) {
  SetScores set;
  set.name = std::move(name);
  set.simulation = simulation;
  set.transmitters = scores.front().evaluation.rows.size();
  set.scores = std::move(scores);
  return set;
}

TEST(MethodComparison, WithBaselinesAddsBothOnceAndKeepsTheOrder) {
  const Method c = Candidate();
  const std::vector<Method> given{c, c, Method::kStrongest};
  const std::vector<Method> out = WithBaselines(given);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0], c);
  EXPECT_EQ(out[1], Method::kStrongest);
  EXPECT_EQ(out[2], Method::kTopCentroid);
  const std::vector<Method> all = WithBaselines(AllMethods());
  EXPECT_EQ(all.size(), AllMethods().size());
}

TEST(MethodComparison, WinsAgainstTheBetterBaselineTiesIncluded) {
  const Method c = Candidate();
  // Medians: strongest 4, centroid10 3 → the better baseline is 3.
  SetScores set = Set("a", false,
                      {Score(c, {1, 2, 9}), Score(Method::kStrongest, {2, 4, 6}),
                       Score(Method::kTopCentroid, {1, 3, 5})});
  EXPECT_DOUBLE_EQ(BetterBaselineMedian(set), 3.0);
  EXPECT_EQ(WinsSet(set, c), std::optional<bool>(true));
  EXPECT_EQ(WinsSet(set, Method::kStrongest), std::nullopt);  // a baseline itself
  EXPECT_EQ(WinsSet(set, Method::kTopCentroid), std::nullopt);

  set.scores[0] = Score(c, {0, 3, 7});  // median 3 = the baseline's: a win (≤)
  EXPECT_EQ(WinsSet(set, c), std::optional<bool>(true));
  set.scores[0] = Score(c, {0, 3.01, 7});
  EXPECT_EQ(WinsSet(set, c), std::optional<bool>(false));
  set.scores[0] = Score(c, {kNoValue, kNoValue, kNoValue});  // no estimate at all: no win
  EXPECT_EQ(WinsSet(set, c), std::optional<bool>(false));

  // Without baselines there is nothing to win against.
  const SetScores alone = Set("b", false, {Score(c, {1, 2, 3})});
  EXPECT_TRUE(std::isnan(BetterBaselineMedian(alone)));
  EXPECT_EQ(WinsSet(alone, c), std::nullopt);
  for (Method other : AllMethods()) {  // a method the set did not run
    if (other != c && !IsBaseline(other)) {
      EXPECT_EQ(WinsSet(set, other), std::nullopt);
    }
  }
}

TEST(MethodComparison, PoolsRealSetsWithKnownAnswers) {
  const Method c = Candidate();
  const std::vector<SetScores> sets{
      // c wins (2 ≤ min(4, 3)); 2 of 3 inside (1 ≤ 1.5, 2 > 1, 9 ≤ 10).
      Set("a", false,
          {Score(c, {1, 2, 9}, {1.5, 1.0, 10.0}), Score(Method::kStrongest, {2, 4, 6}),
           Score(Method::kTopCentroid, {1, 3, 5})}),
      // c loses (2 > min(1, 2)); 1 of 2 inside (3 ≤ 4, 1 > 0.5).
      Set("b", false,
          {Score(c, {3, 1}, {4.0, 0.5}), Score(Method::kStrongest, {1, 1}),
           Score(Method::kTopCentroid, {2, 2})}),
      // A simulation: would change every pooled number of c, must be left out.
      Set("sim", true,
          {Score(c, {100}, {0.1}), Score(Method::kStrongest, {1}),
           Score(Method::kTopCentroid, {1})}),
  };
  const std::vector<PooledScore> pooled = PoolSets(sets);
  ASSERT_EQ(pooled.size(), 3u);
  const PooledScore& p = pooled[0];
  EXPECT_EQ(p.method, c);
  EXPECT_EQ(p.sets, 2u);
  EXPECT_EQ(p.transmitters, 5u);
  EXPECT_EQ(p.estimated, 5u);
  // Errors {1, 1, 2, 3, 9}: median 2; p90 at h = 0.9·4 = 3.6: 3 + 0.6·(9 − 3) = 6.6.
  EXPECT_DOUBLE_EQ(p.median_m, 2.0);
  EXPECT_NEAR(p.p90_m, 6.6, 1e-12);
  EXPECT_EQ(p.with_r95, 5u);
  EXPECT_EQ(p.inside95, 3u);
  EXPECT_DOUBLE_EQ(p.coverage, 0.6);
  EXPECT_DOUBLE_EQ(p.min_set_coverage, 0.5);
  EXPECT_DOUBLE_EQ(p.median_r95_m, 1.5);  // {0.5, 1, 1.5, 4, 10}
  EXPECT_EQ(p.sets_won, 1u);
  EXPECT_EQ(p.sets_compared, 2u);

  const PooledScore& strongest = pooled[1];
  EXPECT_EQ(strongest.method, Method::kStrongest);
  EXPECT_DOUBLE_EQ(strongest.median_m, 2.0);  // {1, 1, 2, 4, 6}
  EXPECT_EQ(strongest.sets_compared, 0u);     // baselines are not scored against themselves
  EXPECT_EQ(strongest.with_r95, 0u);
  EXPECT_TRUE(std::isnan(strongest.coverage));
  EXPECT_TRUE(std::isnan(strongest.min_set_coverage));
  EXPECT_TRUE(std::isnan(strongest.median_r95_m));

  // Only simulations: nothing pooled.
  EXPECT_TRUE(PoolSets(std::vector<SetScores>{sets[2]}).empty());
}

TEST(MethodComparison, MissingEstimatesCountAsTransmittersNotErrors) {
  const Method c = Candidate();
  const std::vector<SetScores> sets{
      Set("a", false, {Score(c, {1, kNoValue, 3}, {2.0, kNoValue, 2.0})})};
  const std::vector<PooledScore> pooled = PoolSets(sets);
  ASSERT_EQ(pooled.size(), 1u);
  EXPECT_EQ(pooled[0].transmitters, 3u);
  EXPECT_EQ(pooled[0].estimated, 2u);
  EXPECT_DOUBLE_EQ(pooled[0].median_m, 2.0);
  EXPECT_DOUBLE_EQ(pooled[0].coverage, 0.5);
  EXPECT_DOUBLE_EQ(sets[0].scores[0].median_r95_m, 2.0);
}

Measurement Reading(const std::string& bssid, double x, double y, double rssi, double t) {
  Measurement m;
  m.t_s = t;
  m.bssid = bssid;
  m.x_m = x;
  m.y_m = y;
  m.rssi_dbm = rssi;
  return m;
}

TEST(MethodComparison, CompareMethodsRunsEveryMethodOnTheSameScene) {
  // Two APs on a walked 3 × 3 lattice (1 dB per metre of distance); each AP's strongest
  // reading is 5 m from it, so the strongest-reading baseline errs by exactly 5 m on both.
  ComparisonSet set;
  set.name = "tiny";
  set.truth = {{"02:00:00:00:00:01", 0.0, 0.0}, {"02:00:00:00:00:02", 20.0, 0.0}};
  double t = 0.0;
  for (const KnownAp& ap : set.truth) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        const double x = ap.x_m + 3.0 + 4.0 * i, y = ap.y_m + 4.0 + 4.0 * j;
        const double d = std::hypot(x - ap.x_m, y - ap.y_m);
        set.measurements.push_back(Reading(ap.bssid, x, y, -40.0 - d, t));
        t += 1.0;
      }
    }
  }
  const std::vector<Method> methods = WithBaselines(AllMethods());
  const SetScores out = CompareMethods(set, methods, 1);
  EXPECT_EQ(out.name, "tiny");
  EXPECT_FALSE(out.simulation);
  EXPECT_EQ(out.transmitters, 2u);
  ASSERT_EQ(out.scores.size(), methods.size());
  for (std::size_t k = 0; k < methods.size(); ++k) {
    SCOPED_TRACE(std::string(MethodName(methods[k])));
    EXPECT_EQ(out.scores[k].method, methods[k]);
    EXPECT_EQ(out.scores[k].evaluation.rows.size(), 2u);
    EXPECT_GE(out.scores[k].time_s, 0.0);
    EXPECT_TRUE(std::isfinite(out.scores[k].evaluation.median_m));
  }
  for (const MethodScore& s : out.scores) {
    if (s.method != Method::kStrongest) continue;
    EXPECT_DOUBLE_EQ(s.evaluation.median_m, 5.0);
    EXPECT_DOUBLE_EQ(s.evaluation.p90_m, 5.0);
  }
  EXPECT_THROW(CompareMethods(set, methods, -1), std::invalid_argument);
}

}  // namespace
}  // namespace apmap::locate
