// AP-localisation speed (issue 4 §4): the ring kernel's evaluations per second per core, and
// the "campus" job — a synthetic 300 × 200 m floor, 200 APs at random positions, 2 000
// measurements each at random positions within 80 m of their AP (400 000 in all; RSSI from
// C = −30 dBm, n = 3.75 with 4 dB shadowing, e uniform in 0–5 m), --method thesis, 0.5 m grid,
// all cores; and "one large AP" — a single AP with 100 000 measurements (same recipe), whose
// grid is shared out between threads (GridEstimatorSettings::threads). Results and the
// command line: docs/performance.md.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cmath>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "apmap/core/units.h"
#include "apmap/locate/ap_locator.h"
#include "apmap/locate/grid_estimator.h"
#include "apmap/locate/ring_kernel.h"
#include "apmap/radio/path_loss.h"

namespace {

using apmap::Measurement;

// Measurements of one AP at (ax, ay), uniform in the disc of radius 80 m around it: RSSI
// from C = −30 dBm, n = 3.75 plus 4 dB shadowing, e ~ U(0, 5) m. The distributions live as
// long as the generator (the normal one keeps a spare value), so a data set depends only on
// the seed and the sequence of calls.
struct ApMeasurementGenerator {
  explicit ApMeasurementGenerator(unsigned seed) : rng(seed) {}

  void Add(double ax, double ay, const std::string& bssid, int count,
           std::vector<Measurement>& out) {
    for (int k = 0; k < count; ++k) {
      const double r = 80.0 * std::sqrt(unit(rng)), phi = 2.0 * apmap::kPi * unit(rng);
      Measurement m;
      m.t_s = k;
      m.bssid = bssid;
      m.x_m = ax + r * std::cos(phi);
      m.y_m = ay + r * std::sin(phi);
      m.rssi_dbm = std::min(model.RssiAtDistance(std::max(r, 0.5)) + shadow(rng), -1.0);
      m.e_m = ue(rng);
      out.push_back(std::move(m));
    }
  }

  std::mt19937 rng;
  std::uniform_real_distribution<double> unit{0.0, 1.0}, ue{0.0, 5.0};
  std::normal_distribution<double> shadow{0.0, 4.0};
  apmap::radio::PathLossModel model{-30.0, 3.75};
};

std::vector<Measurement> Campus() {
  ApMeasurementGenerator gen(300200);
  std::uniform_real_distribution<double> ux(0.0, 300.0), uy(0.0, 200.0);
  std::vector<Measurement> out;
  out.reserve(400000);
  for (int ap = 0; ap < 200; ++ap) {
    const double ax = ux(gen.rng), ay = uy(gen.rng);
    const std::string bssid = fmt::format("00:1b:00:00:{:02x}:{:02x}", ap / 256, ap % 256);
    gen.Add(ax, ay, bssid, 2000, out);
  }
  return out;
}

const std::vector<Measurement>& CampusData() {
  static const std::vector<Measurement> data = Campus();
  return data;
}

// One AP's rings evaluated cell by cell (what the coarse-to-fine leaves and dense grids do).
void BM_RingKernel(benchmark::State& state) {
  const auto& all = CampusData();
  const std::vector<Measurement> one(all.begin(), all.begin() + 2000);
  apmap::locate::RingSettings rs;
  rs.fusion =
      state.range(0) == 0 ? apmap::locate::Fusion::kSum : apmap::locate::Fusion::kLogLikelihood;
  const apmap::locate::RingSet rings = apmap::locate::BuildRings(one, rs, 0.0, 0.0);
  double sink = 0.0;
  double x = 0.0;
  for (auto _ : state) {
    sink += apmap::locate::EvaluateFast(rings, x, 17.0);
    x += 0.5;
    if (x > 200.0) x = 0.0;
  }
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(state.iterations() * static_cast<long long>(rings.padded()));
  state.SetLabel(state.range(0) == 0 ? "thesis sum" : "log-likelihood");
}
BENCHMARK(BM_RingKernel)->Arg(0)->Arg(1);

// The whole campus job (as `apmap locate --method thesis` runs it, minus file I/O).
void BM_CampusJob(benchmark::State& state) {
  const auto& data = CampusData();
  apmap::locate::LocateSettings s;
  s.method = apmap::locate::Method::kThesis;
  s.threads = static_cast<int>(state.range(0));
  unsigned long long evaluations = 0;
  for (auto _ : state) {
    const auto summary = apmap::locate::LocateAccessPoints(data, s);
    benchmark::DoNotOptimize(summary.aps.data());
  }
  (void)evaluations;
  state.SetItemsProcessed(state.iterations() * static_cast<long long>(data.size()));
}
BENCHMARK(BM_CampusJob)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

// One campus AP, dense fast grid versus coarse-to-fine (the algorithmic step).
void BM_CampusOneAp(benchmark::State& state) {
  const auto& all = CampusData();
  const std::vector<Measurement> one(all.begin(), all.begin() + 2000);
  apmap::locate::GridEstimatorSettings g;
  g.search = state.range(0) == 0 ? apmap::locate::GridSearch::kCoarseToFine
                                 : apmap::locate::GridSearch::kDenseFast;
  std::size_t cells = 0;
  for (auto _ : state) {
    const auto est = apmap::locate::EstimateOnGrid(one, g);
    cells = est.cells_evaluated;
    benchmark::DoNotOptimize(est.x_m);
  }
  state.counters["cells_evaluated"] = static_cast<double>(cells);
  state.SetLabel(state.range(0) == 0 ? "coarse-to-fine" : "dense fast");
}
BENCHMARK(BM_CampusOneAp)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The dense fast grid of one campus AP with its rows shared out between threads (argument).
void BM_CampusOneApDenseThreads(benchmark::State& state) {
  const auto& all = CampusData();
  const std::vector<Measurement> one(all.begin(), all.begin() + 2000);
  apmap::locate::GridEstimatorSettings g;
  g.search = apmap::locate::GridSearch::kDenseFast;
  g.threads = static_cast<int>(state.range(0));
  int threads_used = 0;
  for (auto _ : state) {
    const auto est = apmap::locate::EstimateOnGrid(one, g);
    threads_used = est.threads_used;
    benchmark::DoNotOptimize(est.x_m);
  }
  state.counters["threads_used"] = threads_used;
}
BENCHMARK(BM_CampusOneApDenseThreads)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// One large AP: 100 000 measurements within 80 m (the campus recipe), --method thesis, 0.5 m
// grid, coarse-to-fine, with 1 or 2 threads (argument) inside the one grid. Wall time.
const std::vector<Measurement>& LargeApData() {
  static const std::vector<Measurement> data = [] {
    ApMeasurementGenerator gen(100000);
    std::vector<Measurement> out;
    out.reserve(100000);
    gen.Add(150.0, 100.0, "00:1b:00:01:00:00", 100000, out);
    return out;
  }();
  return data;
}

void BM_OneLargeAp(benchmark::State& state) {
  const auto& data = LargeApData();
  apmap::locate::GridEstimatorSettings g;
  g.search = apmap::locate::GridSearch::kCoarseToFine;
  g.rings.fusion = apmap::locate::Fusion::kSum;  // --method thesis
  g.threads = static_cast<int>(state.range(0));
  apmap::locate::GridEstimate est;
  const unsigned long long before = apmap::locate::RingEvaluationCounter();
  for (auto _ : state) {
    est = apmap::locate::EstimateOnGrid(data, g);
    benchmark::DoNotOptimize(est.x_m);
  }
  const double evaluations = static_cast<double>(apmap::locate::RingEvaluationCounter() - before);
  state.counters["threads_used"] = est.threads_used;
  state.counters["cells_evaluated"] = static_cast<double>(est.cells_evaluated);
  state.counters["ring_evaluations"] =
      benchmark::Counter(evaluations, benchmark::Counter::kAvgIterations);
  state.SetLabel(
      fmt::format("cell ({}, {}), A {:.2f} m2, r95 {:.3f} m", est.i, est.j, est.a_m2, est.r95_m));
}
BENCHMARK(BM_OneLargeAp)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
