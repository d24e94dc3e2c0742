// ScanLocator::Locate and ParticleFilter::Update allocate nothing once constructed: global
// operator new counts calls while a window is open (tests/alloc_counter.h). Scans
// of a simulated two-floor grid of APs (two floors searched per scan, negative information on,
// readings of BSSIDs longer than the short-string buffer, a scan without map APs) — and the
// fixes must be the ones LocateScan gives, bit for bit.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "alloc_counter.h"
#include "apmap/position/particle_filter.h"
#include "apmap/position/scan_locator.h"
#include "position/scene.h"

namespace apmap::position {
namespace {

using testing::GridAps;
using testing::MapOf;
using testing::Simulate;
using testing::TrueAp;

std::vector<TrueAp> TwoFloors() {
  std::vector<TrueAp> world = GridAps(6, 4, 15.0, 0);
  for (const TrueAp& a : GridAps(6, 4, 15.0, 1)) world.push_back(a);
  return world;
}

std::vector<Scan> Scans(const std::vector<TrueAp>& world, int count) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0.0, 90.0), uy(0.0, 60.0);
  std::vector<Scan> scans;
  for (int k = 0; k < count; ++k) {
    Scan s = Simulate(world, ux(rng), uy(rng), k % 2, 6.0, rng);
    s.t_s = k;
    scans.push_back(s);
  }
  Scan strangers;  // no map AP: the early return
  strangers.observations.push_back({"12:34:56:78:9a:bc", "", -50.0, 2437.0, 0.0});
  scans.push_back(strangers);
  return scans;
}

TEST(ScanLocatorAllocation, LocateAllocatesNothingAfterConstruction) {
  const auto world = TwoFloors();
  const ApMap map(MapOf(world, 3.0, true));
  const std::vector<Scan> scans = Scans(world, 40);
  std::vector<Fix> expected;
  for (const Scan& s : scans) expected.push_back(LocateScan(map, s));

  ScanLocator locator(map);
  std::vector<Fix> got(scans.size());
  apmap::testing::StartCountingAllocations();
  for (std::size_t k = 0; k < scans.size(); ++k) got[k] = locator.Locate(scans[k]);
  EXPECT_EQ(apmap::testing::StopCountingAllocations(), 0);
  for (std::size_t k = 0; k < scans.size(); ++k) {
    EXPECT_EQ(got[k].ok, expected[k].ok) << k;
    EXPECT_EQ(got[k].x_m, expected[k].x_m) << k;
    EXPECT_EQ(got[k].y_m, expected[k].y_m) << k;
    EXPECT_EQ(got[k].r95_m, expected[k].r95_m) << k;
    EXPECT_EQ(got[k].floor, expected[k].floor) << k;
    EXPECT_EQ(got[k].floor_probability, expected[k].floor_probability) << k;
  }
  EXPECT_FALSE(got.back().ok);
  EXPECT_TRUE(got.front().ok);
}

TEST(ScanLocatorAllocation, ParticleFilterUpdateAllocatesNothing) {
  const auto world = TwoFloors();
  const ApMap map(MapOf(world, 3.0, true));
  std::vector<Scan> scans = Scans(world, 20);
  ParticleFilterSettings s;
  s.particles = 200;
  ParticleFilter filter(map, s);
  filter.StartKnown({45.0, 30.0, 0, 0.0});
  apmap::testing::StartCountingAllocations();
  int used = 0;
  for (const Scan& scan : scans) {
    filter.Predict({scan.t_s, 0.7, 0.3});
    used += filter.Update(scan) ? 1 : 0;
  }
  EXPECT_EQ(apmap::testing::StopCountingAllocations(), 0);
  EXPECT_EQ(used, 20);
}

// The unknown start: initialisation and relocalisation (its candidates) reuse their buffers too.
TEST(ScanLocatorAllocation, UnknownStartAndRelocalisationAllocateNothing) {
  const auto world = TwoFloors();
  const ApMap map(MapOf(world, 3.0, true));
  std::vector<Scan> scans = Scans(world, 20);
  ParticleFilterSettings s;
  s.particles = 200;
  s.relocalisation_probability = 0.5;  // relocalise on (nearly) every scan
  ParticleFilter filter(map, s);
  filter.StartUnknown();
  apmap::testing::StartCountingAllocations();
  for (const Scan& scan : scans) {
    filter.Predict({scan.t_s, 0.7, 0.3});
    filter.Update(scan);
  }
  EXPECT_EQ(apmap::testing::StopCountingAllocations(), 0);
  EXPECT_GT(filter.estimate().relocalisations, 0);
}

}  // namespace
}  // namespace apmap::position
