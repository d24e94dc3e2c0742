// The PDR + WiFi particle filter on simulated walks with known answers (seeded): a straight
// corridor with APs along it, PDR with a heading and step-scale error; known start stays close,
// unknown start converges, walls are respected, the same seed gives the same output bit for bit.
#include "apmap/position/particle_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "apmap/position/fused_walk.h"
#include "apmap/position/wall_map.h"
#include "position/scene.h"

namespace apmap::position {
namespace {

using testing::MapOf;
using testing::Simulate;
using testing::TrueAp;

// Corridor along y at x = 10 m, 120 m long; APs on both sides every 15 m.
std::vector<TrueAp> CorridorAps() {
  std::vector<TrueAp> out;
  for (int k = 0; k < 9; ++k) {
    out.push_back({3.0, 7.5 + 15.0 * k});
    out.push_back({17.0, 15.0 * k});
  }
  return out;
}

struct Walk {
  std::vector<PdrStep> steps;
  std::vector<Scan> scans;
  std::vector<TruthPoint> truth;  // after every step
};

// The walker goes north along x = 10 from y = 2, 0.7 m per step, 1 step/s; the PDR reports
// lengths 10 % long and a heading 0.12 rad (7°) off, with 5 % / 0.03 rad per-step noise; a
// scan every 3 s (the true position, 6 dB shadowing of which half the variance is common to
// the scan: the world the likelihood assumes).
Walk CorridorWalk(const std::vector<TrueAp>& aps, int steps, unsigned seed, bool with_scans) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  Walk w;
  double y = 2.0;
  w.truth.push_back({0.0, 10.0, y, 0, false});
  for (int k = 1; k <= steps; ++k) {
    const double t = k;
    y += 0.7;
    w.truth.push_back({t, 10.0, y, 0, false});
    w.steps.push_back({t, 0.7 * 1.1 * (1.0 + 0.05 * n01(rng)), 0.12 + 0.03 * n01(rng)});
    if (with_scans && k % 3 == 0) {
      Scan s = testing::SimulateCorrelated(aps, 10.0, y, 0, rng);
      s.t_s = t + 0.1;
      w.scans.push_back(s);
    }
  }
  return w;
}

double ErrorAt(const std::vector<FusedPoint>& traj, const TruthPoint& t) {
  const FusedPoint* best = nullptr;
  for (const FusedPoint& p : traj) {
    if (p.t_s <= t.t_s) best = &p;
  }
  return best == nullptr ? std::nan("") : std::hypot(best->x_m - t.x_m, best->y_m - t.y_m);
}

TEST(ParticleFilter, KnownStartStaysOnTheWalkWhereDeadReckoningDrifts) {
  const auto aps = CorridorAps();
  const ApMap map(MapOf(aps, 2.448, false));
  const Walk w = CorridorWalk(aps, 160, 3, true);
  ParticleFilterSettings s;
  s.particles = 1000;
  ParticleFilter f(map, s);
  f.StartKnown({10.0, 2.0, 0, 0.0});
  const auto traj = FuseWalk(f, w.steps, w.scans, 0.0);
  // Dead reckoning alone: 112 m walked, 10 % long and 7° off: ~17 m from the truth at the end.
  double dr_x = 10.0, dr_y = 2.0;
  for (const PdrStep& st : w.steps)
    dr_x -= st.length_m * std::sin(st.heading_rad), dr_y += st.length_m * std::cos(st.heading_rad);
  const double dr_error = std::hypot(dr_x - w.truth.back().x_m, dr_y - w.truth.back().y_m);
  EXPECT_GT(dr_error, 12.0);
  double worst = 0.0;
  std::vector<double> errors;
  for (std::size_t k = 10; k < w.truth.size(); ++k) {
    const double e = ErrorAt(traj, w.truth[k]);
    errors.push_back(e);
    worst = std::max(worst, e);
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 2.5);
  EXPECT_LT(worst, 6.0);
  EXPECT_LT(ErrorAt(traj, w.truth.back()), 3.0);
  // The filter found the PDR's errors: offset ≈ −0.12 rad, scale ≈ 1 / 1.1.
  EXPECT_NEAR(f.estimate().heading_offset_rad, -0.12, 0.08);
  EXPECT_NEAR(f.estimate().step_scale, 1.0 / 1.1, 0.08);
  EXPECT_GT(f.estimate().r95_m, 0.3);
}

TEST(ParticleFilter, UnknownStartConvergesAfterAFewScans) {
  const auto aps = CorridorAps();
  const ApMap map(MapOf(aps, 2.448, false));
  const Walk w = CorridorWalk(aps, 160, 5, true);
  ParticleFilterSettings s;
  s.particles = 3000;
  ParticleFilter f(map, s);
  f.StartUnknown();
  const auto traj = FuseWalk(f, w.steps, w.scans, 0.0);
  ASSERT_FALSE(traj.empty());
  EXPECT_GE(traj.front().t_s, w.scans.front().t_s);  // nothing before the first scan
  // After 10 scans (30 steps) within 5 m, and at the end within 4 m.
  std::vector<double> late;
  for (std::size_t k = 31; k < w.truth.size(); ++k) late.push_back(ErrorAt(traj, w.truth[k]));
  std::sort(late.begin(), late.end());
  EXPECT_LT(late[late.size() / 2], 3.0);
  EXPECT_LT(late[late.size() * 9 / 10], 5.0);
  EXPECT_LT(ErrorAt(traj, w.truth.back()), 4.0);
}

// A misleading first fix (the first three scans come from 90 m up the corridor: a stale
// cached scan list, or a map region whose APs are misplaced): the cloud starts in the wrong
// place. Without relocalisation it never leaves it (the scans can only reweight particles that
// are all wrong); with it, the scans' evidence against the cloud moves it to the walker.
std::vector<double> LateErrorsAfterAMisleadingStart(double relocalisation_probability,
                                                    std::int64_t* relocalisations) {
  const auto aps = CorridorAps();
  const ApMap map(MapOf(aps, 2.448, false));
  Walk w = CorridorWalk(aps, 160, 7, true);
  std::mt19937 rng(8);
  for (int k = 0; k < 3; ++k) {
    const double t = w.scans[static_cast<std::size_t>(k)].t_s;
    w.scans[static_cast<std::size_t>(k)] = testing::SimulateCorrelated(aps, 10.0, 100.0, 0, rng);
    w.scans[static_cast<std::size_t>(k)].t_s = t;
  }
  ParticleFilterSettings s;
  s.particles = 2000;
  s.relocalisation_probability = relocalisation_probability;
  ParticleFilter f(map, s);
  f.StartUnknown();
  const auto traj = FuseWalk(f, w.steps, w.scans, 0.0);
  *relocalisations = f.estimate().relocalisations;
  std::vector<double> late;
  for (std::size_t k = 61; k < w.truth.size(); ++k) late.push_back(ErrorAt(traj, w.truth[k]));
  std::sort(late.begin(), late.end());
  return late;
}

TEST(ParticleFilter, RelocalisationRecoversFromAMisleadingStart) {
  std::int64_t relocalisations = 0;
  const auto off = LateErrorsAfterAMisleadingStart(0.0, &relocalisations);
  EXPECT_EQ(relocalisations, 0);
  const auto on = LateErrorsAfterAMisleadingStart(
      ParticleFilterSettings{}.relocalisation_probability, &relocalisations);
  std::printf(
      "misleading start, steps 61-160: median %.2f m without relocalisation, %.2f m with "
      "(%lld relocalisations)\n",
      off[off.size() / 2], on[on.size() / 2], static_cast<long long>(relocalisations));
  EXPECT_GT(off[off.size() / 2], 15.0);
  EXPECT_LT(on[on.size() / 2], 3.0);
  EXPECT_LT(on[on.size() * 9 / 10], 5.0);
  EXPECT_GE(relocalisations, 1);
}

// After a known start the cloud is never relocalised (the setting changes nothing).
TEST(ParticleFilter, AKnownStartIsNeverRelocalised) {
  const auto aps = CorridorAps();
  const ApMap map(MapOf(aps, 2.448, false));
  const Walk w = CorridorWalk(aps, 60, 9, true);
  std::vector<FusedPoint> traj[2];
  for (int k = 0; k < 2; ++k) {
    ParticleFilterSettings s;
    s.particles = 500;
    s.relocalisation_probability = k == 0 ? 0.0 : 0.5;
    ParticleFilter f(map, s);
    f.StartKnown({10.0, 2.0, 0, 0.0});
    traj[k] = FuseWalk(f, w.steps, w.scans, 0.0);
    EXPECT_EQ(f.estimate().relocalisations, 0);
  }
  ASSERT_EQ(traj[0].size(), traj[1].size());
  for (std::size_t k = 0; k < traj[0].size(); ++k) EXPECT_EQ(traj[0][k].x_m, traj[1][k].x_m);
}

// An absolute heading (the navigator's frame is the map's; here 7° off): the unknown start's
// heading offset starts as a known start's instead of uniform, so the first scans need only
// place the cloud, not also turn it: the track converges sooner.
TEST(ParticleFilter, UnknownStartWithAKnownFrameConvergesSooner) {
  const auto aps = CorridorAps();
  const ApMap map(MapOf(aps, 2.448, false));
  const Walk w = CorridorWalk(aps, 160, 5, true);
  ParticleFilterSettings s;
  s.particles = 3000;
  const auto early_errors = [&](bool heading_known) {
    ParticleFilter f(map, s);
    f.StartUnknown(heading_known);
    const auto traj = FuseWalk(f, w.steps, w.scans, 0.0);
    std::vector<double> e;  // scans 2–10 (steps 6–30)
    for (std::size_t k = 6; k <= 30; ++k) e.push_back(ErrorAt(traj, w.truth[k]));
    std::sort(e.begin(), e.end());
    return e;
  };
  const auto uniform = early_errors(false), known = early_errors(true);
  std::printf("steps 6-30: median %.2f m (uniform heading) vs %.2f m (known frame)\n",
              uniform[uniform.size() / 2], known[known.size() / 2]);
  EXPECT_LT(known[known.size() / 2], 0.8 * uniform[uniform.size() / 2]);
  EXPECT_LT(known[known.size() / 2], 4.0);
}

// A map whose APs are all 8 m off to the east, each AP's r95 saying 2.448 · 8 m (a survey's
// shared drift). Every scan's likelihood peaks 8 m from the walker; blurring it by the map's
// common error (σ_m = √(σ_d² + σ̄_p²)) lets the dead reckoning hold the track, the sharp
// likelihood drags it east.
TEST(ParticleFilter, AScanFromAVagueMapPullsLess) {
  const auto aps = CorridorAps();
  std::vector<MapAp> rows = MapOf(aps, 2.448 * 8.0, false);
  for (MapAp& a : rows) a.x_m += 8.0;
  const ApMap map(rows);
  const Walk w = CorridorWalk(aps, 160, 3, true);
  const auto median_error = [&](bool blur) {
    ParticleFilterSettings s;
    s.particles = 1000;
    s.map_blur = blur;
    ParticleFilter f(map, s);
    f.StartKnown({10.0, 2.0, 0, 0.0});
    const auto traj = FuseWalk(f, w.steps, w.scans, 0.0);
    std::vector<double> e;
    for (const TruthPoint& t : w.truth) e.push_back(ErrorAt(traj, t));
    std::sort(e.begin(), e.end());
    return e[e.size() / 2];
  };
  const double sharp = median_error(false), blurred = median_error(true);
  std::printf("map 8 m off: median %.2f m blurred vs %.2f m sharp\n", blurred, sharp);
  EXPECT_LT(blurred, 0.85 * sharp);
}

// The same map 8 m off, but the question is how the blur's draw is kept: the map's error is the
// same at every scan of this corridor, so a draw that persists over the walk (L = 15 m) can
// follow it, while a fresh draw per scan averages the blur away and the scans' shared pull
// drags the track east again.
TEST(ParticleFilter, AMapErrorSharedByConsecutiveScansIsNotAveragedAway) {
  const auto aps = CorridorAps();
  std::vector<MapAp> rows = MapOf(aps, 2.448 * 8.0, false);
  for (MapAp& a : rows) a.x_m += 8.0;
  const ApMap map(rows);
  const auto median_error = [&](double length_m) {
    std::vector<double> e;
    for (unsigned seed : {3u, 4u, 5u}) {
      const Walk w = CorridorWalk(aps, 160, seed, true);
      ParticleFilterSettings s;
      s.particles = 1000;
      s.seed = seed;
      s.map_error_length_m = length_m;
      ParticleFilter f(map, s);
      f.StartKnown({10.0, 2.0, 0, 0.0});
      const auto traj = FuseWalk(f, w.steps, w.scans, 0.0);
      for (const TruthPoint& t : w.truth) e.push_back(ErrorAt(traj, t));
    }
    std::sort(e.begin(), e.end());
    return e[e.size() / 2];
  };
  const double fresh = median_error(0.0), persistent = median_error(15.0);
  std::printf("map 8 m off: median %.2f m persistent vs %.2f m fresh\n", persistent, fresh);
  EXPECT_LT(persistent, 0.85 * fresh);
}

TEST(ParticleFilter, ParticlesDoNotCrossWalls) {
  const auto aps = CorridorAps();
  const ApMap map(MapOf(aps, 2.448, false));
  // No scans: only the walls correct the 7° heading error (the walker would leave a 4 m wide
  // corridor after ~16 m of dead reckoning).
  const Walk w = CorridorWalk(aps, 120, 7, false);
  const WallMap walls({{8.0, -10.0, 8.0, 200.0}, {12.0, -10.0, 12.0, 200.0}});
  ParticleFilterSettings s;
  s.particles = 1000;
  ParticleFilter free_filter(map, s), walled(map, s, &walls);
  free_filter.StartKnown({10.0, 2.0, 0, 0.0});
  walled.StartKnown({10.0, 2.0, 0, 0.0});
  const auto free_traj = FuseWalk(free_filter, w.steps, w.scans, 0.0);
  const auto walled_traj = FuseWalk(walled, w.steps, w.scans, 0.0);
  EXPECT_LT(free_traj.back().x_m, 5.0);  // drifted out to the west
  for (const FusedPoint& p : walled_traj) {
    EXPECT_GT(p.x_m, 8.0);
    EXPECT_LT(p.x_m, 12.0);
  }
  double outside = 0.0, total = 0.0;  // weight of the particles that crossed
  for (std::size_t j = 0; j < walled.size(); ++j) {
    const double weight = std::exp(walled.particle_log_weight(j));
    total += weight;
    outside += walled.particle_x_m(j) < 8.0 || walled.particle_x_m(j) > 12.0 ? weight : 0.0;
  }
  // A particle that crosses out and back in pays twice, so after resampling a crossed-out one
  // can win a slot again: a few per cent of the weight, never the mean (checked above).
  EXPECT_LT(outside / total, 0.05);
  EXPECT_LT(std::abs(walled_traj.back().y_m - w.truth.back().y_m), 12.0);
}

TEST(ParticleFilter, SameSeedSameOutputBitForBit) {
  const auto aps = CorridorAps();
  const ApMap map(MapOf(aps, 2.448, false));
  const Walk w = CorridorWalk(aps, 60, 9, true);
  ParticleFilterSettings s;
  s.particles = 500;
  s.seed = 42;
  const auto run = [&](std::uint64_t seed) {
    ParticleFilterSettings t = s;
    t.seed = seed;
    ParticleFilter f(map, t);
    f.StartUnknown();
    return FuseWalk(f, w.steps, w.scans, 0.0);
  };
  const auto a = run(42), b = run(42), c = run(43);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(std::memcmp(&a[k].x_m, &b[k].x_m, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&a[k].y_m, &b[k].y_m, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&a[k].r95_m, &b[k].r95_m, sizeof(double)), 0);
  }
  EXPECT_NE(a.back().x_m, c.back().x_m);
}

TEST(ParticleFilter, WithoutScansFollowsDeadReckoning) {
  const ApMap map(MapOf(CorridorAps(), 2.448, false));
  ParticleFilterSettings s;
  s.particles = 2000;
  s.start_heading_sigma_rad = 0.0;
  s.heading_drift_sigma_rad = 0.0;
  s.start_scale_sigma = 0.0;
  s.scale_drift_sigma = 0.0;
  ParticleFilter f(map, s);
  f.StartKnown({0.0, 0.0, 0, 0.0});
  for (int k = 1; k <= 20; ++k) f.Predict({k * 1.0, 1.0, M_PI / 2});  // west, 20 m
  EXPECT_NEAR(f.estimate().x_m, -20.0 * std::exp(-0.5 * 0.08 * 0.08), 0.3);
  EXPECT_NEAR(f.estimate().y_m, 0.0, 0.3);
  // Spread: √20 steps of 15 % length and 0.08 rad heading noise, plus the 0.5 m start.
  EXPECT_GT(f.estimate().r95_m, 1.0);
  EXPECT_LT(f.estimate().r95_m, 6.0);
  EXPECT_EQ(f.estimate().steps, 20);
}

// Particles on two floors at once (floor changes allowed): each floor's particles are
// weighted with that floor's terms. A known start on the wrong floor (0) of a walker on floor
// 1, with a floor change possible at every step: the cloud moves to floor 1 and stays there.
TEST(ParticleFilter, ParticlesOnTwoFloorsAreWeightedByTheirOwnFloor) {
  std::vector<TrueAp> aps = CorridorAps();
  const std::size_t per_floor = aps.size();
  for (std::size_t k = 0; k < per_floor; ++k) {
    TrueAp a = aps[k];
    a.floor = 1;
    aps.push_back(a);
  }
  for (std::size_t k = 0; k < per_floor; ++k) aps[k].floor = 0;
  const ApMap map(MapOf(aps, 2.448, true));
  std::mt19937 rng(12);
  std::vector<PdrStep> steps;
  std::vector<Scan> scans;
  for (int k = 1; k <= 60; ++k) {
    steps.push_back({static_cast<double>(k), 0.7, 0.0});
    if (k % 3 == 0) {
      Scan scan = Simulate(aps, 10.0, 2.0 + 0.7 * k, 1, 6.0, rng);
      scan.t_s = k + 0.1;
      scans.push_back(scan);
    }
  }
  ParticleFilterSettings s;
  s.particles = 1000;
  s.floor_change_probability = 0.05;
  ParticleFilter f(map, s);
  f.StartKnown({10.0, 2.0, 0, 0.0});
  const auto traj = FuseWalk(f, steps, scans, 0.0);
  ASSERT_FALSE(traj.empty());
  EXPECT_TRUE(traj.back().has_floor);
  EXPECT_EQ(traj.back().floor, 1);
  int on_floor_1 = 0;
  for (std::size_t k = traj.size() / 2; k < traj.size(); ++k) on_floor_1 += traj[k].floor == 1;
  EXPECT_EQ(on_floor_1, static_cast<int>(traj.size() - traj.size() / 2));
  EXPECT_LT(std::hypot(traj.back().x_m - 10.0, traj.back().y_m - 44.0), 4.0);
}

TEST(ParticleFilter, InvalidSettingsThrow) {
  const ApMap map(MapOf(CorridorAps(), 2.448, false));
  ParticleFilterSettings s;
  s.particles = 0;
  EXPECT_THROW(ParticleFilter(map, s), std::invalid_argument);
  s = {};
  s.scan_exponent = 0.0;
  EXPECT_THROW(ParticleFilter(map, s), std::invalid_argument);
}

TEST(WallMap, CrossingIsAProperIntersection) {
  const WallMap walls({{0.0, 0.0, 10.0, 0.0}, {5.0, -5.0, 5.0, -1.0}});
  EXPECT_TRUE(walls.Crosses(2.0, -1.0, 2.0, 1.0));
  EXPECT_FALSE(walls.Crosses(2.0, 1.0, 3.0, 2.0));
  EXPECT_FALSE(walls.Crosses(11.0, -1.0, 11.0, 1.0));  // past the wall's end
  EXPECT_FALSE(walls.Crosses(2.0, 0.0, 4.0, 0.0));     // along the wall
  EXPECT_TRUE(walls.Crosses(4.0, -3.0, 6.0, -3.0));
  EXPECT_FALSE(walls.Crosses(100.0, 100.0, 101.0, 101.0));  // beyond all walls
  EXPECT_TRUE(walls.Crosses(-15.0, -0.5, 25.0, 0.5));       // a long move over many cells
  EXPECT_FALSE(walls.Crosses(std::nan(""), 0.0, 1.0, 1.0));
  // A box of 10^5 km: coarser cells, the same answers.
  const WallMap huge({{0.0, 0.0, 10.0, 0.0}, {-1e8, -1e8, -1e8 + 1.0, -1e8}});
  EXPECT_TRUE(huge.Crosses(2.0, -1.0, 2.0, 1.0));
  EXPECT_FALSE(huge.Crosses(2.0, 1.0, 3.0, 2.0));
  const WallMap degenerate({{1.0, 1.0, 1.0, 1.0}});
  EXPECT_EQ(degenerate.size(), 0u);
  EXPECT_EQ(degenerate.dropped(), 1u);
}

}  // namespace
}  // namespace apmap::position
