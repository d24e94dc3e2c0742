// The moved-AP rule (moved_ap.h, after ichnaea's station blocklist): a fixed AP is never
// blocked; readings 400 m apart block it, forget what was stored, keep it blocked for 48 h
// (readings meanwhile forgotten too), then learn it afresh; repeated moves block it long-term
// until it has been tracked for more months than it was blocked.
#include "apmap/locate/moved_ap.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "apmap/locate/hygiene.h"

namespace apmap::locate {
namespace {

constexpr double kHourS = 3600.0;
constexpr double kDayS = 24.0 * kHourS;
constexpr const char* kAp = "00:1a:1e:00:30:01";
constexpr const char* kOther = "00:1a:1e:00:30:02";

// What a site's store holds: readings with their batch and its time.
struct Site {
  std::vector<Measurement> rows;
  std::vector<std::int64_t> batches;
  std::vector<double> received_s;
  std::vector<ApBlock> blocks;
  std::int64_t next_batch = 1;

  // One batch at time t_s: 10 readings of bssid along 20 m of corridor starting at x0_m.
  void Batch(const std::string& bssid, double x0_m, double t_s) {
    for (int i = 0; i < 10; ++i) {
      Measurement m;
      m.bssid = bssid;
      m.ssid = "office";
      m.t_s = t_s + i;
      m.x_m = x0_m + 2.0 * i;
      m.y_m = 5.0;
      m.rssi_dbm = -60.0;
      rows.push_back(m);
      batches.push_back(next_batch);
      received_s.push_back(t_s);
    }
    ++next_batch;
  }

  // The worker's step: the rule, then the new state stored (upserted by BSSID).
  MovedApResult Run(double now_s) {
    MovedApResult r = ApplyMovedApRule(rows, batches, received_s, {}, blocks, now_s);
    for (const ApBlock& b : r.blocks) {
      bool found = false;
      for (ApBlock& s : blocks) {
        if (s.bssid == b.bssid) {
          s = b;
          found = true;
        }
      }
      if (!found) blocks.push_back(b);
    }
    return r;
  }

  // How many readings of bssid the map would use.
  static std::size_t Kept(const MovedApResult& r, const Site& site, const std::string& bssid) {
    std::size_t n = 0;
    for (std::size_t k = 0; k < site.rows.size(); ++k) {
      n += site.rows[k].bssid == bssid && r.keep[k] != 0 ? 1 : 0;
    }
    return n;
  }
};

TEST(MovedAp, FixedApIsNeverBlocked) {
  Site site;
  const double t0 = 1.7e9;
  for (int day = 0; day < 5; ++day) site.Batch(kAp, 10.0 * day, t0 + day * kDayS);  // 0-98 m
  const MovedApResult r = site.Run(t0 + 5 * kDayS);
  EXPECT_EQ(r.new_blocks, 0u);
  EXPECT_TRUE(r.blocks.empty());
  EXPECT_TRUE(r.blocked.empty());
  EXPECT_EQ(Site::Kept(r, site, kAp), 50u);
}

TEST(MovedAp, MoveBlocksFor48HoursThenTheApIsLearntAfresh) {
  Site site;
  const double t0 = 1.7e9;
  site.Batch(kAp, 0.0, t0);
  site.Batch(kOther, 0.0, t0);
  EXPECT_EQ(site.Run(t0).new_blocks, 0u);
  // Two days later the AP is heard 400 m away: not one fixed AP.
  const double moved_s = t0 + 2 * kDayS;
  site.Batch(kAp, 400.0, moved_s);
  MovedApResult r = site.Run(moved_s);
  EXPECT_EQ(r.new_blocks, 1u);
  ASSERT_EQ(r.blocks.size(), 1u);
  EXPECT_EQ(r.blocks[0].bssid, kAp);
  EXPECT_EQ(r.blocks[0].block_count, 1);
  EXPECT_EQ(r.blocks[0].block_first_s, moved_s);
  EXPECT_EQ(r.blocks[0].block_last_s, moved_s);
  EXPECT_EQ(r.blocks[0].forget_through_batch, 3);
  ASSERT_EQ(r.blocked.size(), 1u);
  EXPECT_EQ(r.blocked[0].flags, kFlagMoved | kFlagNoEstimate);
  EXPECT_FALSE(r.blocked[0].has_position);
  EXPECT_NE(r.blocked[0].note.find("span 418 m (> 250 m"), std::string::npos) << r.blocked[0].note;
  EXPECT_EQ(Site::Kept(r, site, kAp), 0u);
  EXPECT_EQ(Site::Kept(r, site, kOther), 10u);  // other APs are not touched
  // 47 h later, readings at the new place: still blocked, and they are forgotten too.
  site.Batch(kAp, 400.0, moved_s + 47 * kHourS);
  r = site.Run(moved_s + 47 * kHourS);
  EXPECT_EQ(r.new_blocks, 0u);
  ASSERT_EQ(r.blocks.size(), 1u);
  EXPECT_EQ(r.blocks[0].block_count, 1);
  EXPECT_EQ(r.blocks[0].forget_through_batch, 4);
  ASSERT_EQ(r.blocked.size(), 1u);
  EXPECT_NE(r.blocked[0].note.find("blocked as moved until"), std::string::npos);
  EXPECT_EQ(Site::Kept(r, site, kAp), 0u);
  // After 48 h: the readings of later batches give it a position again (only those).
  site.Batch(kAp, 405.0, moved_s + 49 * kHourS);
  r = site.Run(moved_s + 49 * kHourS);
  EXPECT_EQ(r.new_blocks, 0u);
  EXPECT_TRUE(r.blocked.empty());
  EXPECT_EQ(Site::Kept(r, site, kAp), 10u);
  for (std::size_t k = 0; k < site.rows.size(); ++k) {
    if (r.keep[k] != 0 && site.rows[k].bssid == kAp) {
      EXPECT_EQ(site.batches[k], 5);
    }
  }
  // NotForgotten (what the worker checks contributors on) agrees.
  const std::vector<unsigned char> not_forgotten =
      NotForgotten(site.rows, site.batches, site.blocks);
  EXPECT_EQ(not_forgotten, r.keep);
}

TEST(MovedAp, ReadingsTooFarApartInOneBatchBlockANewAp) {  // ichnaea's "new block"
  Site site;
  site.Batch(kAp, 0.0, 1.7e9);
  site.Batch(kAp, 1000.0, 1.7e9);
  const MovedApResult r = site.Run(1.7e9 + 10.0);
  EXPECT_EQ(r.new_blocks, 1u);
  EXPECT_EQ(Site::Kept(r, site, kAp), 0u);
}

TEST(MovedAp, RepeatedMovesBlockLongTermUntilOutlivedByMonths) {
  Site site;
  const double t0 = 1.7e9;
  site.Batch(kAp, 0.0, t0);
  site.Batch(kAp, 400.0, t0 + kDayS);
  EXPECT_EQ(site.Run(t0 + kDayS).new_blocks, 1u);
  // Re-admitted after 48 h, heard at a third place 400 m from the second: block 2.
  site.Batch(kAp, 400.0, t0 + 4 * kDayS);
  EXPECT_EQ(Site::Kept(site.Run(t0 + 4 * kDayS), site, kAp), 10u);
  site.Batch(kAp, 800.0, t0 + 5 * kDayS);
  MovedApResult r = site.Run(t0 + 5 * kDayS);
  EXPECT_EQ(r.new_blocks, 1u);
  ASSERT_EQ(r.blocks.size(), 1u);
  EXPECT_EQ(r.blocks[0].block_count, 2);
  EXPECT_EQ(r.blocks[0].block_first_s, t0 + kDayS);
  // 2 blocks in its first month: long-term, also a week later with consistent readings.
  site.Batch(kAp, 800.0, t0 + 12 * kDayS);
  r = site.Run(t0 + 12 * kDayS);
  ASSERT_EQ(r.blocked.size(), 1u);
  EXPECT_NE(r.blocked[0].note.find("long-term"), std::string::npos) << r.blocked[0].note;
  EXPECT_EQ(Site::Kept(r, site, kAp), 0u);
  // Two months after its first reading 2 blocks are no longer more than its months: readings
  // after that are used again.
  site.Batch(kAp, 800.0, t0 + 61 * kDayS);
  r = site.Run(t0 + 61 * kDayS);
  EXPECT_TRUE(r.blocked.empty());
  EXPECT_EQ(Site::Kept(r, site, kAp), 10u);
}

TEST(MovedAp, ReadingsNotConsideredAreNeitherTestedNorKept) {
  Site site;
  site.Batch(kAp, 0.0, 1.7e9);
  site.Batch(kAp, 1000.0, 1.7e9);  // e.g. a poisoner's batch, outvoted by the consensus check
  std::vector<unsigned char> considered(site.rows.size(), 1);
  for (std::size_t k = 10; k < 20; ++k) considered[k] = 0;
  const MovedApResult r = ApplyMovedApRule(site.rows, site.batches, site.received_s, considered,
                                           site.blocks, 1.7e9 + 10.0);
  EXPECT_EQ(r.new_blocks, 0u);
  EXPECT_EQ(Site::Kept(r, site, kAp), 10u);
  EXPECT_THROW(ApplyMovedApRule(site.rows, site.batches, {}, {}, {}, 0.0), std::invalid_argument);
  EXPECT_THROW(ApplyMovedApRule(site.rows, site.batches, site.received_s, {}, {}, 0.0,
                                {.max_distance_m = 0.0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace apmap::locate
