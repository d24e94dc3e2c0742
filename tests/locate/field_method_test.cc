// The default method ("field", issue 8): its pieces (geometric median, GP-discrepancy fit),
// its fallbacks, its calibration on simulated scenes with model discrepancy, and a real excerpt.
#include "apmap/locate/field_method.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "apmap/formats/aps/ap_files.h"
#include "apmap/formats/track/measurement_file.h"
#include "apmap/locate/ap_locator.h"
#include "apmap/locate/baselines.h"
#include "apmap/locate/geometric_median.h"
#include "test_data.h"

namespace apmap::locate {
namespace {

TEST(GeometricMedian, KnownAnswers) {
  // Collinear: the middle point.
  const std::vector<Point2> line{{0, 0}, {1, 0}, {5, 0}};
  Point2 g = GeometricMedian(line);
  EXPECT_NEAR(g.x_m, 1.0, 1e-6);
  EXPECT_NEAR(g.y_m, 0.0, 1e-6);
  // Equilateral triangle: the centre (all angles < 120°).
  const double h = std::sqrt(3.0) / 2.0;
  const std::vector<Point2> tri{{0, 0}, {1, 0}, {0.5, h}};
  g = GeometricMedian(tri);
  EXPECT_NEAR(g.x_m, 0.5, 1e-6);
  EXPECT_NEAR(g.y_m, h / 3.0, 1e-6);
  // An angle ≥ 120° at a vertex: that vertex (Fermat point).
  const std::vector<Point2> obtuse{{0, 0}, {10, 0.5}, {-10, 0.5}};
  g = GeometricMedian(obtuse);
  EXPECT_NEAR(g.x_m, 0.0, 1e-6);
  EXPECT_NEAR(g.y_m, 0.0, 1e-6);
  // One vote far off does not move the median of the two that agree.
  const std::vector<Point2> outlier{{2, 2}, {2, 2}, {100, -50}};
  g = GeometricMedian(outlier);
  EXPECT_NEAR(g.x_m, 2.0, 1e-9);
  EXPECT_NEAR(g.y_m, 2.0, 1e-9);
  EXPECT_NEAR(MaxDistance(outlier, g), std::hypot(98.0, 52.0), 1e-9);
  EXPECT_EQ(GeometricMedian({}).x_m, 0.0);
}

// A survey of places on a 1 m lattice of corridors; RSSI from the log-distance law with an AP
// height h_true (the estimators assume 1 m), a smooth random discrepancy field (sum of bumps:
// walls, shelves) and white fast fading, quantised to 1 dB.
struct DiscrepancyScene {
  double ap_x = 0.0, ap_y = 0.0, c = -40.0, n = 2.5, h_true = 2.0;
  double bump_db = 4.0, bump_m = 2.0, fading_db = 2.0;
};
std::vector<Measurement> Survey(const DiscrepancyScene& s, unsigned seed, double x1 = 30.0,
                                double y1 = 20.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> ux(-5.0, x1 + 5.0), uy(-5.0, y1 + 5.0);
  struct Bump {
    double x, y, a;
  };
  std::vector<Bump> bumps;
  for (int k = 0; k < 40; ++k) bumps.push_back({ux(rng), uy(rng), s.bump_db * normal(rng)});
  std::vector<Measurement> out;
  for (double x = 0.0; x <= x1; x += 1.0) {
    for (double y = 0.0; y <= y1; y += 1.0) {
      const bool corridor = std::fmod(x, 10.0) == 0.0 || std::fmod(y, 10.0) == 0.0;
      if (!corridor) continue;
      double field = 0.0;
      for (const Bump& b : bumps) {
        field += b.a * std::exp(-((x - b.x) * (x - b.x) + (y - b.y) * (y - b.y)) /
                                (2.0 * s.bump_m * s.bump_m));
      }
      const double r2 =
          (x - s.ap_x) * (x - s.ap_x) + (y - s.ap_y) * (y - s.ap_y) + s.h_true * s.h_true;
      for (int scan = 0; scan < 2; ++scan) {
        Measurement m;
        m.bssid = "02:00:00:00:00:01";
        m.x_m = x;
        m.y_m = y;
        m.rssi_dbm =
            std::round(s.c - 5.0 * s.n * std::log10(r2) + field + s.fading_db * normal(rng));
        if (m.rssi_dbm > -95.0) out.push_back(m);
      }
    }
  }
  return out;
}

TEST(FieldEstimator, FindsAnApOnTheWalkedCorridor) {
  DiscrepancyScene s;
  s.ap_x = 13.0;
  s.ap_y = 10.5;
  const std::vector<Measurement> m = Survey(s, 7);
  const FieldEstimate f = EstimateField(m);
  ASSERT_TRUE(f.ok);
  EXPECT_LT(std::hypot(f.x_m - s.ap_x, f.y_m - s.ap_y), 2.0);
  EXPECT_GT(f.n, 1.5);
  EXPECT_LT(f.n, 4.0);
}

TEST(FieldEstimator, FitsTheApHeightAboveThePhone) {
  // A ceiling AP 2.5 m above the phone, no discrepancy: the marginal likelihood must prefer a
  // large h over the old fixed 1 m (with h = 1 m the flat top near the AP is fitted by moving
  // it), and the position must stay close.
  DiscrepancyScene s;
  s.ap_x = 15.0;
  s.ap_y = 10.0;
  s.h_true = 2.5;
  s.bump_db = 0.0;
  s.fading_db = 1.0;
  const std::vector<Measurement> m = Survey(s, 3);
  const FieldEstimate f = EstimateField(m);
  ASSERT_TRUE(f.ok);
  EXPECT_GE(f.height_m, 2.0);
  EXPECT_LT(std::hypot(f.x_m - s.ap_x, f.y_m - s.ap_y), 1.0);
  FieldSettings fixed;
  fixed.fit_height = false;
  s.h_true = 0.5;  // a desk AP: the fit must pick a small h
  const FieldEstimate low = EstimateField(Survey(s, 4));
  ASSERT_TRUE(low.ok);
  EXPECT_LE(low.height_m, 1.0);
  EXPECT_DOUBLE_EQ(EstimateField(m, fixed).height_m, 1.0);  // not fitted: the setting
}

TEST(FieldEstimator, SmoothedPeakIgnoresASingleLoudScan) {
  // One reading 2 dB louder than any other, 12 m from the AP (a reflection, a phone held up):
  // the strongest reading follows it, the smoothed peak stays at the AP.
  DiscrepancyScene s;
  s.ap_x = 10.0;
  s.ap_y = 10.0;
  s.bump_db = 0.0;
  std::vector<Measurement> m = Survey(s, 5);
  Measurement spike = m.front();
  spike.x_m = 22.0;
  spike.y_m = 10.0;
  spike.rssi_dbm = StrongestReadings(m, 1).front().rssi_dbm + 2.0;
  m.push_back(spike);
  EXPECT_DOUBLE_EQ(StrongestSample(m).x_m, 22.0);
  const FieldEstimate f = EstimateField(m);
  ASSERT_TRUE(f.ok);
  EXPECT_LT(std::hypot(f.peak_x_m - s.ap_x, f.peak_y_m - s.ap_y), 1.5);
}

TEST(FieldEstimator, PosteriorRadiusKnownAnswers) {
  // Two modes of equal mass at (±4, 0) (an AP beside a straight walk: its mirror image).
  FieldEstimate f;
  f.near_probability = 1.0;
  f.posterior = {{-4.0, 0.0, 0.5, 1.0}, {4.0, 0.0, 0.5, 1.0}};
  EXPECT_DOUBLE_EQ(PosteriorRadius(f, 0.0, 0.0), 4.0);  // between them: both at 4 m
  EXPECT_DOUBLE_EQ(PosteriorRadius(f, 4.0, 0.0), 8.0);  // on one: the other is 8 m away
  EXPECT_DOUBLE_EQ(PosteriorRadius(f, 4.0, 0.0, 0.4), 0.0);
  // The more probable regime decides which mass counts: here the far cell's.
  f.near_probability = 0.2;
  f.posterior = {{0.0, 0.0, 0.5, 0.9}, {10.0, 0.0, 0.5, 0.1}};
  EXPECT_DOUBLE_EQ(PosteriorRadius(f, 0.0, 0.0), 10.0);
}

TEST(FieldMethod, RadiusCarriesTheReadingsDeadReckoningError) {
  DiscrepancyScene s;
  s.ap_x = 13.0;
  s.ap_y = 10.0;
  std::vector<Measurement> m = Survey(s, 9);
  const FieldMethodResult surveyed = LocateFieldMethod(m, FieldSettings{}, JointSettings{});
  for (Measurement& k : m) k.e_m = 4.0;  // a walk 4 m off on average
  const FieldMethodResult walked = LocateFieldMethod(m, FieldSettings{}, JointSettings{});
  ASSERT_TRUE(surveyed.ok && walked.ok);
  EXPECT_DOUBLE_EQ(walked.x_m, surveyed.x_m);  // the position does not use e
  EXPECT_NEAR(walked.r95_m * walked.r95_m,
              surveyed.r95_m * surveyed.r95_m + (kReadingError95 * 4.0) * (kReadingError95 * 4.0),
              1e-9);
}

TEST(FieldMethod, KeepsAnApOutsideTheWalkedArea) {
  // The far regime: the AP 8 m beyond the survey's east end; the strongest reading is at the
  // end of the walk, 8 m off. Both model votes must carry the estimate out.
  DiscrepancyScene s;
  s.ap_x = 38.0;
  s.ap_y = 10.0;
  s.bump_db = 2.0;
  const std::vector<Measurement> m = Survey(s, 11);
  const PointEstimate strongest = StrongestSample(m);
  const double strongest_err = std::hypot(strongest.x_m - s.ap_x, strongest.y_m - s.ap_y);
  const FieldMethodResult r = LocateFieldMethod(m, FieldSettings{}, JointSettings{});
  ASSERT_TRUE(r.ok);
  EXPECT_FALSE(r.fallback);
  const double err = std::hypot(r.x_m - s.ap_x, r.y_m - s.ap_y);
  EXPECT_GT(strongest_err, 7.0);
  EXPECT_LT(err, 0.6 * strongest_err);
  EXPECT_LE(err, r.r95_m);
}

TEST(FieldMethod, CalibratedOnScenesWithModelDiscrepancy) {
  // 30 scenes: APs within 2 m of a corridor (the common real case), the wrong h, correlated
  // discrepancy and fading. The 95 % radius must hold the truth about 95 % of the time
  // without being useless.
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> along(2.0, 28.0), off(-2.0, 2.0), c(-50.0, -35.0),
      n(2.0, 3.2);
  int inside = 0;
  std::vector<double> errors, radii;
  constexpr int kScenes = 30;
  for (int k = 0; k < kScenes; ++k) {
    DiscrepancyScene s;
    s.ap_x = along(rng);
    s.ap_y = 10.0 + off(rng);
    s.c = c(rng);
    s.n = n(rng);
    const FieldMethodResult r = LocateFieldMethod(Survey(s, 100u + static_cast<unsigned>(k)),
                                                  FieldSettings{}, JointSettings{});
    ASSERT_TRUE(r.ok);
    const double err = std::hypot(r.x_m - s.ap_x, r.y_m - s.ap_y);
    errors.push_back(err);
    radii.push_back(r.r95_m);
    inside += err <= r.r95_m ? 1 : 0;
  }
  std::sort(errors.begin(), errors.end());
  std::sort(radii.begin(), radii.end());
  EXPECT_GE(inside, 27);                                           // ≥ 90 %
  EXPECT_LT(errors[kScenes / 2], 2.0);                             // median error
  EXPECT_LT(radii[kScenes / 2], 4.0 * errors[kScenes / 2] + 1.0);  // not useless
}

TEST(FieldMethod, LineDegeneracyKnownAnswers) {
  // Places on the x axis, every 0.5 m over 40 m: σ_⊥ = 0, c = 1, and from 3 m off the line
  // with h = 0 the AP may be anywhere within ±3 m across it: 3 + 3 m from the estimate;
  // with h = 4 m, D = 5 m and 3 + 5 m.
  std::vector<Point2> line;
  for (int k = -40; k <= 40; ++k) line.push_back({0.5 * k, 0.0});
  LineDegeneracy d = LineDegeneracyRadius(line, 0.0, 3.0, 0.0);
  EXPECT_NEAR(d.perpendicular_spread_m, 0.0, 1e-6);
  EXPECT_NEAR(std::abs(d.offset_m), 3.0, 1e-9);
  EXPECT_NEAR(d.collinearity, 1.0, 1e-9);
  EXPECT_NEAR(d.r95_m, 6.0, 1e-6);
  d = LineDegeneracyRadius(line, 0.0, 3.0, 4.0);
  EXPECT_NEAR(d.distance_m, 5.0, 1e-9);
  EXPECT_NEAR(d.r95_m, 8.0, 1e-6);
  // Two places ±1 m across the line at its nearest point (weights 1/r⁴ make them count):
  // σ_⊥ > 0 and c < 1.
  line.push_back({0.0, 1.0});
  line.push_back({0.0, -1.0});
  const LineDegeneracy crossed = LineDegeneracyRadius(line, 0.0, 0.0, 1.0);
  EXPECT_GT(crossed.perpendicular_spread_m, 0.3);
  EXPECT_LT(crossed.collinearity, 0.7);
  // A 1 m grid around the AP: the across-track offset is observed, r_line is below h.
  std::vector<Point2> grid;
  for (int i = -10; i <= 10; ++i) {
    for (int j = -10; j <= 10; ++j) grid.push_back({1.0 * i, 1.0 * j});
  }
  const LineDegeneracy g = LineDegeneracyRadius(grid, 0.3, 0.4, 1.5);
  EXPECT_GT(g.perpendicular_spread_m, 0.5 * g.distance_m);
  EXPECT_LT(g.r95_m, 1.5);
  EXPECT_EQ(LineDegeneracyRadius(std::vector<Point2>{{1.0, 1.0}}, 0.0, 0.0, 1.0).r95_m, 0.0);
}

// RSSI of an AP at (ap_x, ap_y), h_true above the phones, at the given places: log-distance
// law, a smooth discrepancy (sum of bumps) and fading, 2 scans per place, 1 dB steps.
std::vector<Measurement> SurveyAt(const std::vector<Point2>& places, const DiscrepancyScene& s,
                                  unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> ux(-5.0, 35.0), uy(-10.0, 10.0);
  struct Bump {
    double x, y, a;
  };
  std::vector<Bump> bumps;
  for (int k = 0; k < 40; ++k) bumps.push_back({ux(rng), uy(rng), s.bump_db * normal(rng)});
  std::vector<Measurement> out;
  for (const Point2& p : places) {
    double field = 0.0;
    for (const Bump& b : bumps) {
      field += b.a * std::exp(-((p.x_m - b.x) * (p.x_m - b.x) + (p.y_m - b.y) * (p.y_m - b.y)) /
                              (2.0 * s.bump_m * s.bump_m));
    }
    const double r2 = (p.x_m - s.ap_x) * (p.x_m - s.ap_x) + (p.y_m - s.ap_y) * (p.y_m - s.ap_y) +
                      s.h_true * s.h_true;
    for (int scan = 0; scan < 2; ++scan) {
      Measurement m;
      m.bssid = "02:00:00:00:00:01";
      m.x_m = p.x_m;
      m.y_m = p.y_m;
      m.rssi_dbm = std::round(s.c - 5.0 * s.n * std::log10(r2) + field + s.fading_db * normal(rng));
      if (m.rssi_dbm > -95.0) out.push_back(m);
    }
  }
  return out;
}

TEST(FieldMethod, RadiusHoldsAnApBesideAStraightCorridor) {
  // A corridor survey (two lines 0.6 m apart, 0.6 m steps over 33 m, as the Feng corridor) and
  // APs 3.5–4.5 m off it in the rooms beside it, 0.5 m above the phones: across the corridor
  // only d² + h² is observed, so r_line must be large (≥ 1.5 m) and the radius must hold the
  // truth, while a 2-D grid survey of the same APs keeps r_line below 1 m and the radius within
  // 10 % of what it is without it. (These simulated scenes are held even without r_line — the
  // votes disagree by 2–5 m here — so the overconfidence of the real fengms-corridor set, votes
  // agreeing on the line, is not reproduced; the test guards the term's size on both
  // geometries.)
  std::vector<Point2> corridor, grid;
  for (int k = 0; k <= 55; ++k) {
    corridor.push_back({0.6 * k, 0.0});
    corridor.push_back({0.6 * k, 0.6});
  }
  for (int i = 0; i <= 30; ++i) {
    for (int j = -8; j <= 8; ++j) grid.push_back({1.0 * i, 1.0 * j});
  }
  int inside = 0;
  constexpr int kScenes = 6;
  for (int k = 0; k < kScenes; ++k) {
    DiscrepancyScene s;
    s.ap_x = 6.0 + 4.0 * k;
    s.ap_y = 3.5 + 0.2 * k;
    s.h_true = 0.5;
    s.bump_db = 2.0;
    const unsigned seed = 300u + static_cast<unsigned>(k);
    const FieldMethodResult line =
        LocateFieldMethod(SurveyAt(corridor, s, seed), FieldSettings{}, JointSettings{});
    ASSERT_TRUE(line.ok && !line.fallback);
    const double err = std::hypot(line.x_m - s.ap_x, line.y_m - s.ap_y);
    inside += err <= line.r95_m ? 1 : 0;
    EXPECT_GT(line.r95_line_m, 1.5) << k;  // the corridor is degenerate across
    const FieldMethodResult area =
        LocateFieldMethod(SurveyAt(grid, s, seed), FieldSettings{}, JointSettings{});
    ASSERT_TRUE(area.ok && !area.fallback);
    EXPECT_LE(std::hypot(area.x_m - s.ap_x, area.y_m - s.ap_y), area.r95_m) << k;
    EXPECT_LT(area.r95_line_m, 1.0) << k;  // not inflated: at most h + a little
    EXPECT_LT(area.r95_m,
              1.1 * std::sqrt(area.r95_m * area.r95_m - area.r95_line_m * area.r95_line_m))
        << k;
  }
  EXPECT_EQ(inside, kScenes);
}

TEST(FieldMethod, TooFewPlacesFallsBackToTheTopTenCentroidAndSaysSo) {
  std::vector<Measurement> m;
  for (int k = 0; k < 6; ++k) {
    Measurement a;
    a.bssid = "02:00:00:00:00:01";
    a.x_m = k % 2 == 0 ? 0.0 : 4.0;  // two places only
    a.y_m = 0.0;
    a.rssi_dbm = k % 2 == 0 ? -50.0 : -60.0;
    m.push_back(a);
  }
  const FieldMethodResult r = LocateFieldMethod(m, FieldSettings{}, JointSettings{});
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(r.fallback);
  const PointEstimate c = TopWeightedCentroid(m, 10);
  EXPECT_DOUBLE_EQ(r.x_m, c.x_m);
  EXPECT_GE(r.r95_m, kHeightBlur95M);
  // At least the range of the strongest reading (−50 dBm): 10^((−35 + 50)/25) = 3.98 m (here
  // the readings' spread gives 4.10 m); one weak sighting at −80 dBm can be 63 m away.
  EXPECT_GE(r.r95_m, std::pow(10.0, 15.0 / 25.0));
  const std::vector<Measurement> weak{[] {
    Measurement a;
    a.bssid = "02:00:00:00:00:02";
    a.rssi_dbm = -80.0;
    return a;
  }()};
  EXPECT_NEAR(LocateFieldMethod(weak, FieldSettings{}, JointSettings{}).r95_m,
              std::pow(10.0, 45.0 / 25.0), 1e-9);
  EXPECT_NE(r.note.find("too few distinct positions"), std::string::npos);
  // Through the locator: the row says centroid10 and carries the fallback flag.
  LocateSettings s;
  const LocateSummary sum = LocateAccessPoints(m, s);
  ASSERT_EQ(sum.aps.size(), 1u);
  EXPECT_EQ(sum.aps[0].method, Method::kTopCentroid);
  EXPECT_NE(sum.aps[0].flags & kFlagFallback, 0u);
  EXPECT_TRUE(std::isfinite(sum.aps[0].r95_m));
}

TEST(FieldMethod, RejectedJointFitVotesWithTheCentroidNotItsGridCell) {
  // Five places: enough for the field fit (4), too few for the joint fit (6), whose vote then
  // goes to the top-10 centroid, and the note says why.
  std::vector<Measurement> m;
  for (int k = 0; k < 5; ++k) {
    for (int scan = 0; scan < 3; ++scan) {
      Measurement a;
      a.bssid = "02:00:00:00:00:01";
      a.x_m = 2.0 * k;
      a.y_m = 0.0;
      a.rssi_dbm = std::round(-40.0 - 25.0 * std::log10(std::hypot(a.x_m - 4.0, 1.5))) - scan;
      m.push_back(a);
    }
  }
  const FieldMethodResult r = LocateFieldMethod(m, FieldSettings{}, JointSettings{});
  ASSERT_TRUE(r.ok);
  EXPECT_FALSE(r.fallback);
  EXPECT_NE(r.note.find("centroid10 (joint: "), std::string::npos) << r.note;
  // The median of field, centroid and strongest: at the walk's loud middle, never far off.
  EXPECT_LT(std::hypot(r.x_m - 4.0, r.y_m), 2.0);
}

TEST(FieldMethod, NeverMergesBssids) {
  // Two BSSIDs of one aligned block, same SSID, 2.4 and 5 GHz, 30 m apart in truth: joint's
  // merge rule would consider them; the default locates each alone.
  std::vector<Measurement> m;
  for (int k = 0; k <= 60; ++k) {
    for (int ap = 0; ap < 2; ++ap) {
      Measurement a;
      a.bssid = ap == 0 ? "00:11:22:33:44:50" : "00:11:22:33:44:51";
      a.ssid = "office";
      a.freq_mhz = ap == 0 ? 5180.0 : 2412.0;
      a.x_m = 0.5 * k;
      a.y_m = 0.0;
      const double apx = ap == 0 ? 5.0 : 25.0;
      a.rssi_dbm = std::round(-40.0 - 25.0 * std::log10(std::hypot(a.x_m - apx, 1.0)));
      m.push_back(a);
    }
  }
  const LocateSummary sum = LocateAccessPoints(m, LocateSettings{});
  ASSERT_EQ(sum.aps.size(), 2u);
  for (const ApResult& r : sum.aps) EXPECT_EQ(r.flags & kFlagMerged, 0u);
  EXPECT_NEAR(sum.aps[0].x_m, 5.0, 1.5);
  EXPECT_NEAR(sum.aps[1].x_m, 25.0, 1.5);
}

TEST(FieldMethod, RealUjiGeotecExcerpt) {
  // Three beacons of the UJI BLE Geotec zone (CC BY 4.0, tests/data/locate/uji_geo_excerpt).
  const auto meas =
      formats::ReadMeasurements(apmap::testing::FixturePath("locate/uji_geo_excerpt/meas.csv"));
  const auto truth =
      formats::ReadApTruth(apmap::testing::FixturePath("locate/uji_geo_excerpt/truth.csv"));
  ASSERT_EQ(truth.size(), 3u);
  const LocateSummary sum = LocateAccessPoints(meas, LocateSettings{});
  ASSERT_EQ(sum.aps.size(), 3u);
  double worst = 0.0;
  for (const formats::ApTruth& t : truth) {
    const auto it = std::find_if(sum.aps.begin(), sum.aps.end(),
                                 [&](const ApResult& r) { return r.bssid == t.bssid; });
    ASSERT_NE(it, sum.aps.end());
    EXPECT_EQ(it->method, Method::kField);
    const double err = std::hypot(it->x_m - t.x_m, it->y_m - t.y_m);
    EXPECT_LE(err, it->r95_m) << t.bssid;
    worst = std::max(worst, err);
  }
  EXPECT_LT(worst, 1.3);  // achieved 1.09 m (strongest reading: 1.44 m)
}

}  // namespace
}  // namespace apmap::locate
