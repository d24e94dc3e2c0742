// The poisoning guard (contributor_consensus.h) on the simulated office survey (thesis §10.2,
// survey_simulator.h): honest phones lose nothing, and one phone whose every reading is placed
// 30 m off is outvoted on every AP, so that the map is the clean one again.
#include "apmap/locate/contributor_consensus.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <map>
#include <vector>

#include "apmap/locate/ap_locator.h"
#include "apmap/locate/survey_simulator.h"

namespace apmap::locate {
namespace {

// A survey's walks (a gap of more than 60 s between scans starts a new walk) dealt round-robin
// to `phones` contributors with ids first_id, first_id + 1, ...
std::vector<std::int64_t> DealWalks(const std::vector<Measurement>& rows, int phones,
                                    std::int64_t first_id) {
  std::vector<std::int64_t> ids;
  int walk = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (k > 0 && rows[k].t_s - rows[k - 1].t_s > 60.0) ++walk;
    ids.push_back(first_id + walk % phones);
  }
  return ids;
}

std::map<std::string, ApResult> ByBssid(const LocateSummary& s) {
  std::map<std::string, ApResult> out;
  for (const ApResult& r : s.aps) out[r.bssid] = r;
  return out;
}

double Distance(const ApResult& a, const ApResult& b) {
  return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m);
}

LocateSettings Settings() {
  LocateSettings s;
  s.threads = 2;
  return s;
}

// The survey's readings cut into `phones` consecutive parts (each phone walked other routes,
// to other desks, so its geometry differs from the others').
std::vector<std::int64_t> ConsecutiveParts(const std::vector<Measurement>& rows, int phones) {
  std::vector<std::int64_t> ids;
  const std::size_t part =
      (rows.size() + static_cast<std::size_t>(phones) - 1) / static_cast<std::size_t>(phones);
  for (std::size_t k = 0; k < rows.size(); ++k)
    ids.push_back(1 + static_cast<std::int64_t>(k / part));
  return ids;
}

TEST(ContributorConsensus, HonestPhonesLoseNothing) {
  // Five surveys (seeds), each walked by 3 and by 6 phones taking turns, and by 3 phones each
  // walking a third of the routes: nobody is outvoted, nothing is left out, so the map is
  // exactly LocateAccessPoints on every reading.
  double largest_ratio = 0.0;
  for (unsigned seed : {2011u, 2012u, 2013u, 2014u, 2015u}) {
    const Survey survey = SimulateSurvey({.seed = seed});
    for (int split = 0; split < 3; ++split) {
      const std::vector<std::int64_t> ids = split == 2
                                                ? ConsecutiveParts(survey.measurements, 3)
                                                : DealWalks(survey.measurements, 3 + 3 * split, 1);
      const ConsensusResult r = CheckContributorConsensus(survey.measurements, ids, Settings());
      EXPECT_EQ(r.aps_checked, survey.aps.size()) << "seed " << seed << ", split " << split;
      EXPECT_TRUE(r.aps.empty()) << "seed " << seed << ", split " << split << ": " << r.aps[0].bssid
                                 << " contributor " << r.aps[0].outvoted[0].contributor_id << " "
                                 << r.aps[0].outvoted[0].distance_m << " m > "
                                 << r.aps[0].outvoted[0].threshold_m << " m";
      EXPECT_EQ(r.readings_left_out, 0u);
      largest_ratio = std::max(largest_ratio, r.largest_kept_ratio);
    }
  }
  std::cout << "largest d/T of an honest phone: " << largest_ratio << '\n';
  EXPECT_LT(largest_ratio, 0.9);  // measured 0.68: honest phones are well inside the threshold
}

TEST(ContributorConsensus, FewerThanThreeVotersChangeNothing) {
  const Survey survey = SimulateSurvey({});
  std::vector<Measurement> rows = survey.measurements;
  std::vector<std::int64_t> ids = DealWalks(rows, 1, 1);
  // A second phone with all its readings 30 m off: two voters cannot tell who is wrong.
  const Survey other = SimulateSurvey({.seed = 7});
  for (Measurement m : other.measurements) {
    m.x_m += 30.0;
    rows.push_back(m);
    ids.push_back(2);
  }
  const ConsensusResult r = CheckContributorConsensus(rows, ids, Settings());
  EXPECT_EQ(r.aps_checked, 0u);
  EXPECT_TRUE(r.aps.empty());
  EXPECT_EQ(r.readings_left_out, 0u);
}

// Three honest phones (the survey of seed 2011, its 18 walks dealt among them) and a fourth
// phone that walked the office just as much (another survey, seed 7) but submits every reading
// 30 m east of where it was taken.
TEST(ContributorConsensus, ShiftedContributorIsOutvotedAndTheCleanMapComesBack) {
  const Survey honest = SimulateSurvey({});
  std::vector<Measurement> rows = honest.measurements;
  std::vector<std::int64_t> ids = DealWalks(rows, 3, 1);
  const Survey other = SimulateSurvey({.seed = 7});
  std::size_t poisoned = 0;
  for (Measurement m : other.measurements) {
    m.x_m += 30.0;
    m.device = "poisoner";
    rows.push_back(m);
    ids.push_back(4);
    ++poisoned;
  }
  const LocateSettings s = Settings();
  const auto clean = ByBssid(LocateAccessPoints(honest.measurements, s));
  const auto pooled = ByBssid(LocateAccessPoints(rows, s));
  const ConsensusResult r = CheckContributorConsensus(rows, ids, s);
  LocateSummary guarded_summary = LocateAccessPoints(KeptMeasurements(rows, r.keep), s);
  MarkOutvoted(guarded_summary.aps, r.aps);
  const auto guarded = ByBssid(guarded_summary);

  EXPECT_EQ(r.aps_checked, honest.aps.size());
  EXPECT_EQ(r.left_out_site_wide, std::vector<std::int64_t>{4});
  EXPECT_EQ(r.readings_left_out, poisoned);  // all of its readings, nobody else's
  std::map<std::string, const OutvotedAp*> outvoted;
  for (const OutvotedAp& ap : r.aps) {
    outvoted[ap.bssid] = &ap;
    ASSERT_EQ(ap.outvoted.size(), 1u) << ap.bssid;
    EXPECT_EQ(ap.outvoted[0].contributor_id, 4) << ap.bssid;  // only the shifted phone
    EXPECT_EQ(ap.voters, 4u);
  }
  ASSERT_EQ(outvoted.size(), honest.aps.size());
  double worst_pooled_m = 0.0, worst_guarded_m = 0.0;
  std::size_t direct = 0;  // APs where the shift itself exceeded the threshold
  for (const SurveyAp& truth : honest.aps) {
    const ApResult& c = clean.at(truth.bssid);
    const ApResult& g = guarded.at(truth.bssid);
    const OutvotedContributor& o = outvoted.at(truth.bssid)->outvoted[0];
    const double pulled_m = Distance(pooled.at(truth.bssid), c);
    const double guarded_m = Distance(g, c);
    std::cout << truth.name << ": pooled " << pulled_m << " m from the clean map, guarded "
              << guarded_m << " m; shifted phone " << o.distance_m << " m from the others"
              << (o.site_wide ? ", left out site-wide" : ", outvoted here at T = ")
              << (o.site_wide ? std::string() : std::to_string(o.threshold_m) + " m") << '\n';
    // AP5 and AP6 are outside the walked area, seen through the atrium; one phone's estimate
    // of them has a 95 % radius of 40-60 m, within which the shift hides: there the phone goes
    // because it was outvoted directly on at least half of the others (inside the walked area
    // one phone locates an AP within a few metres, so a 30 m shift stands out).
    if (truth.name == "AP5" || truth.name == "AP6") {
      EXPECT_TRUE(o.site_wide) << truth.name;
    }
    if (!o.site_wide) ++direct;
    EXPECT_NE(g.flags & kFlagOutvoted, 0u) << truth.name;
    EXPECT_NE(g.note.find("left out"), std::string::npos) << truth.name;
    worst_pooled_m = std::max(worst_pooled_m, pulled_m);
    worst_guarded_m = std::max(worst_guarded_m, guarded_m);
  }
  EXPECT_GE(2 * direct, honest.aps.size());  // the site-wide rule's condition, met on its own
  // Without the guard the shifted phone drags the map (5-44 m); with it the map is the clean
  // one (the same readings).
  EXPECT_GT(worst_pooled_m, 20.0);
  EXPECT_LT(worst_guarded_m, 0.01);
}

// One phone shifted on some APs only (a poisoner targeting two APs): outvoted on those two,
// fewer than min_outvoted_aps, so it keeps its readings of the others.
TEST(ContributorConsensus, TargetedShiftIsOutvotedOnlyWhereItDisagrees) {
  const Survey honest = SimulateSurvey({});
  std::vector<Measurement> rows = honest.measurements;
  std::vector<std::int64_t> ids = DealWalks(rows, 3, 1);
  const Survey other = SimulateSurvey({.seed = 7});
  const std::string ap2 = honest.aps[1].bssid, ap3 = honest.aps[2].bssid;
  for (Measurement m : other.measurements) {
    if (m.bssid == ap2 || m.bssid == ap3) m.x_m += 30.0;
    rows.push_back(m);
    ids.push_back(4);
  }
  const ConsensusResult r = CheckContributorConsensus(rows, ids, Settings());
  EXPECT_TRUE(r.left_out_site_wide.empty());
  ASSERT_EQ(r.aps.size(), 2u);
  EXPECT_EQ(r.aps[0].bssid, ap2);
  EXPECT_EQ(r.aps[1].bssid, ap3);
  std::size_t targeted = 0;
  for (const Measurement& m : other.measurements) targeted += m.bssid == ap2 || m.bssid == ap3;
  EXPECT_EQ(r.readings_left_out, targeted);
  for (const OutvotedAp& ap : r.aps) {
    ASSERT_EQ(ap.outvoted.size(), 1u);
    EXPECT_EQ(ap.outvoted[0].contributor_id, 4);
    EXPECT_FALSE(ap.outvoted[0].site_wide);
  }
}

TEST(ContributorConsensus, BadInputIsRefused) {
  const std::vector<Measurement> rows(3);
  const std::vector<std::int64_t> ids(2, 1);
  EXPECT_THROW(CheckContributorConsensus(rows, ids, Settings()), std::invalid_argument);
  EXPECT_THROW(CheckContributorConsensus(rows, std::vector<std::int64_t>(3, 1), Settings(),
                                         {.min_contributors = 2}),
               std::invalid_argument);
}

}  // namespace
}  // namespace apmap::locate
