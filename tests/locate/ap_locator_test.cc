#include "apmap/locate/ap_locator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <tuple>
#include <vector>

#include "apmap/locate/ap_evaluation.h"
#include "apmap/locate/incremental_grid.h"
#include "apmap/locate/survey_simulator.h"
#include "scene.h"

namespace apmap::locate {
namespace {

// The joint method's own behaviour (merging, negative information, its fallbacks); the
// default method is tested in field_method_test.cc.
LocateSettings JointMethod() {
  LocateSettings s;
  s.method = Method::kJoint;
  return s;
}

using testing::BoxMeasurements;
using testing::Scene;

std::vector<Measurement> Ap(const std::string& bssid, double x, double y, int count,
                            unsigned seed) {
  auto v = BoxMeasurements(Scene{x, y}, 0, 40, 0, 30, count, seed);
  for (auto& m : v) m.bssid = bssid;
  return v;
}

TEST(ApLocator, BadInputIsFlaggedNeverFatal) {
  std::vector<Measurement> all = Ap("00:00:00:00:00:01", 20, 15, 200, 1);
  all[3].rssi_dbm = 7.0;  // RSSI above 0 dBm
  all[4].rssi_dbm = std::nan("");
  all[5].x_m = std::nan("");
  auto one = Ap("00:00:00:00:00:02", 10, 10, 1, 2);  // an AP heard once
  all.insert(all.end(), one.begin(), one.end());
  auto zero = Ap("00:00:00:00:00:03", 10, 10, 2, 3);
  for (auto& m : zero) m.rssi_dbm = 0.0;  // nothing usable
  all.insert(all.end(), zero.begin(), zero.end());
  for (Method method : {Method::kThesis, Method::kLogLikelihood, Method::kJoint, Method::kCentroid,
                        Method::kStrongest, Method::kBbox}) {
    LocateSettings s;
    s.method = method;
    const LocateSummary sum = LocateAccessPoints(all, s);
    ASSERT_EQ(sum.aps.size(), 3u);
    EXPECT_EQ(sum.measurements_unusable, 5u);
    EXPECT_TRUE(sum.aps[0].has_position);
    EXPECT_NE(sum.aps[0].flags & kFlagBadRssi, 0u);
    EXPECT_LT(std::hypot(sum.aps[0].x_m - 20, sum.aps[0].y_m - 15), 12.0);
    EXPECT_TRUE(sum.aps[1].has_position);  // strongest sample, flagged
    EXPECT_NE(sum.aps[1].flags & kFlagFewScans, 0u);
    EXPECT_FALSE(sum.aps[2].has_position);
    EXPECT_NE(sum.aps[2].flags & kFlagNoEstimate, 0u);
  }
  EXPECT_TRUE(LocateAccessPoints(std::span<const Measurement>{}, LocateSettings{}).aps.empty());
  // The input grouped while read (the CLI's path) gives the same rows and counts.
  const LocateSummary viewed = LocateAccessPoints(all, LocateSettings{});
  BssidReadings grouped;
  for (const Measurement& m : all) grouped.Add(m);
  EXPECT_EQ(grouped.rows(), all.size());
  const LocateSummary consumed = LocateAccessPoints(std::move(grouped), LocateSettings{});
  ASSERT_EQ(consumed.aps.size(), viewed.aps.size());
  EXPECT_EQ(consumed.measurements_unusable, viewed.measurements_unusable);
  for (std::size_t k = 0; k < viewed.aps.size(); ++k) {
    EXPECT_EQ(consumed.aps[k].bssid, viewed.aps[k].bssid);
    EXPECT_EQ(consumed.aps[k].has_position, viewed.aps[k].has_position);
    if (viewed.aps[k].has_position) {
      EXPECT_EQ(consumed.aps[k].x_m, viewed.aps[k].x_m);
    }
    EXPECT_EQ(consumed.aps[k].flags, viewed.aps[k].flags);
  }
}

TEST(ApLocator, NomapSkippedAndFloorOfStrongestSignal) {
  auto a = Ap("00:00:00:00:00:0a", 20, 15, 100, 4);
  for (auto& m : a) m.ssid = "Home_nomap";
  auto b = Ap("00:00:00:00:00:0b", 20, 15, 150, 5);
  for (std::size_t k = 0; k < b.size(); ++k) {
    b[k].has_floor = true;
    b[k].floor = k % 3 == 0 ? 2 : 3;
    if (b[k].floor == 2) b[k].rssi_dbm -= 15.0;  // weaker through the ceiling
  }
  std::vector<Measurement> all = a;
  all.insert(all.end(), b.begin(), b.end());
  const LocateSummary sum = LocateAccessPoints(all, LocateSettings{});
  EXPECT_EQ(sum.aps_nomap, 1u);
  ASSERT_EQ(sum.aps.size(), 1u);
  EXPECT_EQ(sum.aps[0].floor, 3);
  EXPECT_TRUE(sum.aps[0].has_floor);
  EXPECT_EQ(sum.aps[0].n_meas, 100u);
  EXPECT_NE(sum.aps[0].flags & kFlagMultiFloor, 0u);
}

TEST(ApLocator, ThreadsDoNotChangeResults) {
  std::vector<Measurement> all;
  for (int k = 0; k < 6; ++k) {
    auto v = Ap("00:00:00:00:01:0" + std::to_string(k), 5.0 * k, 3.0 * k, 150,
                static_cast<unsigned>(10 + k));
    all.insert(all.end(), v.begin(), v.end());
  }
  LocateSettings s;
  s.method = Method::kThesis;
  s.threads = 1;
  const LocateSummary one = LocateAccessPoints(all, s);
  s.threads = 3;
  const LocateSummary three = LocateAccessPoints(all, s);
  ASSERT_EQ(one.aps.size(), three.aps.size());
  for (std::size_t k = 0; k < one.aps.size(); ++k) {
    EXPECT_EQ(one.aps[k].bssid, three.aps[k].bssid);
    EXPECT_EQ(one.aps[k].x_m, three.aps[k].x_m);
    EXPECT_EQ(one.aps[k].a_m2, three.aps[k].a_m2);
  }
  // One AP of a few small ones is large: its grid is shared between the threads (forced here
  // with no minimum work), with the same result.
  auto big = Ap("00:00:00:00:02:00", 18, 12, 3000, 20);
  all.insert(all.end(), big.begin(), big.end());
  s.grid.min_parallel_evaluations = 0;
  // Joint too: two passes (site prior), merging of the consecutive MACs where the test allows.
  for (Method method : {Method::kThesis, Method::kLogLikelihood, Method::kJoint}) {
    s.method = method;
    s.threads = 1;
    const LocateSummary serial = LocateAccessPoints(all, s);
    s.threads = 2;
    const LocateSummary shared = LocateAccessPoints(all, s);
    ASSERT_EQ(serial.aps.size(), 7u);
    EXPECT_EQ(serial.aps[6].bssid, "00:00:00:00:02:00");
    EXPECT_EQ(serial.site_c_prior_dbm, shared.site_c_prior_dbm);
    EXPECT_LT(std::hypot(serial.aps[6].x_m - 18.0, serial.aps[6].y_m - 12.0), 1.0);

    const auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
    for (std::size_t k = 0; k < serial.aps.size(); ++k) {
      EXPECT_EQ(serial.aps[k].x_m, shared.aps[k].x_m);
      EXPECT_EQ(serial.aps[k].y_m, shared.aps[k].y_m);
      EXPECT_TRUE(same(serial.aps[k].a_m2, shared.aps[k].a_m2)) << k;
      EXPECT_TRUE(same(serial.aps[k].area95_m2, shared.aps[k].area95_m2)) << k;
      EXPECT_TRUE(same(serial.aps[k].c_dbm, shared.aps[k].c_dbm)) << k;
      EXPECT_EQ(serial.aps[k].flags, shared.aps[k].flags);
      EXPECT_EQ(serial.aps[k].note, shared.aps[k].note);
    }
  }
}

TEST(MethodNames, RoundTrip) {
  for (Method m : {Method::kThesis, Method::kLogLikelihood, Method::kJoint, Method::kCentroid,
                   Method::kStrongest, Method::kBbox}) {
    EXPECT_EQ(MethodFromName(MethodName(m)), m);
  }
  EXPECT_FALSE(MethodFromName("magic").has_value());
}

// The simulated thesis test (§10.2): the APs inside the walked area are found within a few
// metres by the thesis method (thesis: ≤ 5 m), the two outside ones much worse (thesis: ~10 m).
TEST(SurveySimulation, ThesisMethodReproducesTable101Pattern) {
  const Survey survey = SimulateSurvey(SurveySettings{});
  EXPECT_EQ(survey.walks, 18);
  ASSERT_EQ(survey.aps.size(), 6u);
  EXPECT_GT(survey.measurements.size(), 3000u);
  LocateSettings s;
  s.method = Method::kThesis;
  const LocateSummary sum = LocateAccessPoints(survey.measurements, s);
  std::vector<EstimatedAp> est;
  for (const auto& r : sum.aps)
    est.push_back({r.bssid, r.x_m, r.y_m, r.a_m2, r.area95_m2, r.r95_m});
  std::vector<KnownAp> truth;
  for (const auto& ap : survey.aps) truth.push_back({ap.bssid, ap.x_m, ap.y_m});
  const ApEvaluation ev = EvaluateAps(est, truth);
  ASSERT_EQ(ev.estimated, 6u);
  double inside_max = 0.0, outside_min = 1e9;
  for (std::size_t k = 0; k < 6; ++k) {
    (k < 4 ? inside_max : outside_min) = k < 4 ? std::max(inside_max, ev.rows[k].error_m)
                                               : std::min(outside_min, ev.rows[k].error_m);
  }
  EXPECT_LT(inside_max, 8.0);
  EXPECT_GT(outside_min, inside_max);
  // The thesis' A for APs is hundreds to thousands of m² (Table 10.1: 725–2357 m²).
  for (const auto& r : ev.rows) EXPECT_GT(r.a_m2, 300.0);
}

TEST(Evaluation, PercentilesAndInside) {
  const std::vector<EstimatedAp> est{{"a", 3, 4, 1, 1, 6}, {"b", 0, 1, 1, 1, 0.5}};
  const std::vector<KnownAp> truth{{"a", 0, 0}, {"b", 0, 0}, {"c", 1, 1}};
  const ApEvaluation ev = EvaluateAps(est, truth);
  EXPECT_EQ(ev.estimated, 2u);
  EXPECT_EQ(ev.missing, 1u);
  EXPECT_DOUBLE_EQ(ev.max_m, 5.0);
  EXPECT_DOUBLE_EQ(ev.inside95_fraction, 0.5);
}

// Adding measurements in batches (the extent moving twice) equals one batch.
TEST(IncrementalGrid, MatchesBatchWithMovingExtent) {
  const Scene scene{20.0, 15.0};
  const auto all = BoxMeasurements(scene, 0, 40, 0, 30, 300, 31);
  std::vector<Measurement> a, b, c;
  for (const auto& m : all) (m.x_m < 15 ? a : m.y_m < 20 ? b : c).push_back(m);
  for (Fusion f : {Fusion::kSum, Fusion::kLogLikelihood}) {
    GridEstimatorSettings s;
    s.rings.fusion = f;
    s.margin_m = 10.0;
    s.res_m = 1.0;
    IncrementalGrid inc(s);
    ASSERT_TRUE(inc.Add(a));
    const GridSpec first = inc.grid().spec;
    ASSERT_TRUE(inc.Add(b));
    ASSERT_TRUE(inc.Add(c));
    EXPECT_NE(inc.grid().spec.nx, first.nx);
    EXPECT_EQ(inc.count(), all.size());
    s.search = GridSearch::kDenseFast;
    const GridEstimate batch = EstimateOnGrid(all, s);
    ASSERT_EQ(inc.grid().spec.nx, batch.grid.spec.nx);
    ASSERT_EQ(inc.grid().spec.ny, batch.grid.spec.ny);
    double worst = 0.0;
    for (std::size_t k = 0; k < batch.grid.values.size(); ++k) {
      worst = std::max(worst, std::fabs(inc.grid().values[k] - batch.grid.values[k]));
    }
    EXPECT_LT(worst, 1e-6 * std::fabs(batch.value_max));
    const GridEstimate est = inc.Estimate();
    EXPECT_EQ(est.i, batch.i);
    EXPECT_EQ(est.j, batch.j);
  }
}

// Negative information: two parallel corridors 20 m apart, APs beyond the first one heard in
// it only. From the first corridor alone an AP at distance d on either side fits equally (the
// mirror image lies between the corridors); that the second corridor never heard it decides.
TEST(ApLocator, NegativeInformationResolvesTheMirrorImage) {
  std::mt19937 rng(115);
  std::normal_distribution<double> shadow(0.0, 3.0);
  std::uniform_real_distribution<double> along(0.0, 60.0), across(0.0, 3.0), where(0.0, 1.0);
  const radio::PathLossModel model{-40.0, 3.0};
  struct Truth {
    double x, y;
  };
  std::vector<Truth> truths;
  std::vector<Measurement> all;
  const auto walk = [&](double y0) {
    Measurement m;
    m.x_m = along(rng);
    m.y_m = y0 + across(rng);
    return m;
  };
  for (int a = 0; a < 10; ++a) {
    const Truth t{10.0 + 40.0 * where(rng), -6.0 - 4.0 * where(rng)};
    truths.push_back(t);
    for (int k = 0; k < 1200; ++k) {
      Measurement m = walk(k % 2 == 0 ? 0.0 : 20.0);
      m.bssid = "00:00:00:00:0a:" + std::to_string(10 + a);
      const double r =
          std::sqrt((m.x_m - t.x) * (m.x_m - t.x) + (m.y_m - t.y) * (m.y_m - t.y) + 1.0);
      m.rssi_dbm = std::round(model.RssiAtDistance(r) + shadow(rng));
      if (m.rssi_dbm < -80.0) continue;  // below the receiver's floor: no record
      all.push_back(m);
    }
  }
  // APs heard everywhere in both corridors mark the places scanned.
  for (int k = 0; k < 2000; ++k) {
    Measurement m = walk(k % 2 == 0 ? 0.0 : 20.0);
    m.bssid = "00:00:00:00:0b:0" + std::to_string(k % 3);
    m.rssi_dbm = -60.0 + std::round(shadow(rng));
    all.push_back(m);
  }
  double sum_without = 0.0, sum_with = 0.0;
  int right_side = 0;
  for (bool negative : {false, true}) {
    LocateSettings s = JointMethod();
    s.joint.negative_information = negative;
    const LocateSummary sum = LocateAccessPoints(all, s);
    ASSERT_EQ(sum.aps.size(), truths.size() + 3);
    for (std::size_t a = 0; a < truths.size(); ++a) {
      const double err = std::hypot(sum.aps[a].x_m - truths[a].x, sum.aps[a].y_m - truths[a].y);
      (negative ? sum_with : sum_without) += err;
      if (negative && sum.aps[a].y_m < 0.0) ++right_side;
    }
  }
  RecordProperty("mean_error_without_m", std::to_string(sum_without / 10.0));
  RecordProperty("mean_error_with_m", std::to_string(sum_with / 10.0));
  EXPECT_GE(right_side, 9);                 // achieved 9 (one falls back to its strongest sample)
  EXPECT_LT(sum_with, 0.65 * sum_without);  // achieved 4.3 m against 7.7 m
}

// A dual-band AP (two BSSIDs of one address block, one SSID, 2.4 and 5 GHz with their own
// path loss) gets one position; two APs with neighbouring MACs on one channel 15 m apart are
// told apart by the likelihood-ratio test and keep their own positions.
TEST(ApLocator, DualBandMergedNeighboursNot) {
  const auto ap = [](const std::string& bssid, double x, double y, radio::PathLossModel model,
                     double freq, unsigned seed) {
    auto v = BoxMeasurements(Scene{x, y, model, 3.0}, 0, 40, 0, 30, 300, seed);
    for (auto& m : v) {
      m.bssid = bssid;
      m.ssid = "corp";
      m.freq_mhz = freq;
    }
    return v;
  };
  std::vector<Measurement> all = ap("00:11:22:33:44:50", 20, 15, {-38.0, 2.4}, 2437.0, 71);
  const auto five = ap("00:11:22:33:44:51", 20, 15, {-47.0, 3.0}, 5180.0, 72);
  const auto n1 = ap("00:11:22:33:55:40", 8, 8, {-40.0, 2.5}, 2412.0, 73);
  const auto n2 = ap("00:11:22:33:55:41", 21, 14, {-40.0, 2.5}, 2412.0, 74);
  for (const auto* v : {&five, &n1, &n2}) all.insert(all.end(), v->begin(), v->end());
  const LocateSummary sum = LocateAccessPoints(all, JointMethod());
  ASSERT_EQ(sum.aps.size(), 4u);
  const ApResult &a = sum.aps[0], &b = sum.aps[1], &c = sum.aps[2], &d = sum.aps[3];
  EXPECT_NE(a.flags & kFlagMerged, 0u);
  EXPECT_NE(b.flags & kFlagMerged, 0u);
  EXPECT_EQ(a.x_m, b.x_m);
  EXPECT_EQ(a.y_m, b.y_m);
  EXPECT_LT(std::hypot(a.x_m - 20.0, a.y_m - 15.0), 1.0);
  EXPECT_NEAR(a.c_dbm - b.c_dbm, 9.0, 3.0);  // each keeps its own path loss
  EXPECT_EQ(a.note, "one AP with 00:11:22:33:44:51");
  EXPECT_EQ(c.flags & kFlagMerged, 0u);
  EXPECT_EQ(d.flags & kFlagMerged, 0u);
  EXPECT_LT(std::hypot(c.x_m - 8.0, c.y_m - 8.0), 2.0);
  EXPECT_LT(std::hypot(d.x_m - 21.0, d.y_m - 14.0), 2.0);
  LocateSettings apart = JointMethod();
  apart.merge_bssids.enabled = false;
  EXPECT_EQ(LocateAccessPoints(all, apart).aps[0].flags & kFlagMerged, 0u);
}

// One place heard from (three readings at one spot): the joint profile is flat, and its
// maximum once was a grid corner 42 m from every reading. Now: the strongest sample.
TEST(ApLocator, OneSpotFallsBackToTheStrongestSample) {
  std::vector<Measurement> one;
  for (double rssi : {-85.0, -86.0, -84.0}) {
    Measurement m;
    m.bssid = "00:00:00:00:00:07";
    m.x_m = m.y_m = 10.0;
    m.rssi_dbm = rssi;
    one.push_back(m);
  }
  const ApResult r = LocateOne(one, JointMethod());
  EXPECT_EQ(r.method, Method::kStrongest);
  EXPECT_NE(r.flags & kFlagFallback, 0u);
  EXPECT_EQ(r.x_m, 10.0);
  EXPECT_EQ(r.y_m, 10.0);
  EXPECT_EQ(r.note, "too few distinct positions");
}

// A 5 GHz radio heard at two places only is left out of its AP's shared fit: it must then be
// located on its own, not reported merged at a position its readings took no part in.
TEST(ApLocator, MemberLeftOutOfTheSharedFitIsNotMerged) {
  auto all = BoxMeasurements(Scene{20.0, 15.0, {-38.0, 2.4}, 3.0}, 0, 40, 0, 30, 300, 81);
  for (auto& m : all) {
    m.bssid = "00:11:22:33:44:50";
    m.freq_mhz = 2437.0;
  }
  for (const auto& [x, y, rssi] : {std::tuple{19.0, 15.0, -52.0},
                                   {19.0, 15.0, -53.0},
                                   {22.0, 16.0, -55.0},
                                   {22.0, 16.0, -56.0}}) {
    Measurement m;
    m.bssid = "00:11:22:33:44:51";
    m.freq_mhz = 5180.0;
    m.x_m = x;
    m.y_m = y;
    m.rssi_dbm = rssi;
    all.push_back(m);
  }
  const LocateSummary sum = LocateAccessPoints(all, JointMethod());
  ASSERT_EQ(sum.aps.size(), 2u);
  EXPECT_EQ(sum.aps[0].flags & kFlagMerged, 0u);
  EXPECT_EQ(sum.aps[1].flags & kFlagMerged, 0u);
  EXPECT_EQ(sum.aps[1].method, Method::kStrongest);
  EXPECT_EQ(sum.aps[1].x_m, 19.0);
  EXPECT_LT(std::hypot(sum.aps[0].x_m - 20.0, sum.aps[0].y_m - 15.0), 1.0);
}

// Coordinates beyond the site extent (hygiene.h) are unusable, counted, and the AP heard only
// there gets no estimate (issue 9: they used to be located, 1e300 away). Binning itself stays
// safe for any finite value: 10^19 m lands in the outermost bin instead of an out-of-range
// float-to-integer conversion (the sanitizer build would report it).
TEST(ApLocator, CoordinatesBeyondTheSiteAreUnusable) {
  std::vector<Measurement> all = Ap("00:00:00:00:00:01", 20, 15, 50, 9);
  for (double x : {2e19, -2e19, 1e300}) {
    Measurement m;
    m.bssid = "00:00:00:00:00:02";
    m.x_m = x;
    m.y_m = -x;
    m.rssi_dbm = -60.0;
    all.push_back(m);
  }
  LocateSettings s;
  s.joint.negative_information = true;
  const LocateSummary sum = LocateAccessPoints(all, s);
  EXPECT_EQ(sum.measurements_unusable, 3u);
  ASSERT_EQ(sum.aps.size(), 2u);
  EXPECT_TRUE(sum.aps[0].has_position);
  EXPECT_FALSE(sum.aps[1].has_position);
  EXPECT_NE(sum.aps[1].flags & kFlagNoEstimate, 0u);
  EXPECT_EQ(CellKey(2e19, 0.5), 4611686018427387904LL);
  EXPECT_EQ(CellKey(-1e300, 2.0), -4611686018427387904LL);
  EXPECT_EQ(CellKey(-0.1, 0.5), -1);
  EXPECT_EQ(CellKey(1.0, 0.5), 2);
}

}  // namespace
}  // namespace apmap::locate
