#include "apmap/locate/grid_estimator.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cassert>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "apmap/core/parallel_for.h"
#include "apmap/core/units.h"
#include "apmap/locate/ring_kernel.h"

namespace apmap::locate {
namespace {

// The A threshold for a maximum vmax.
double Threshold(double vmax, Fusion fusion, double a_fraction) {
  return fusion == Fusion::kSum ? a_fraction * vmax : vmax + std::log(a_fraction);
}

// Posterior density (unnormalised) of a value.
double Density(double value, double vmax, Fusion fusion) {
  return fusion == Fusion::kSum ? std::max(value, 0.0) : std::exp(value - vmax);
}

struct Piece {
  double value;
  double area_m2;
  double mass = 0.0;  // Density · area, filled in by CredibleArea
};

double CredibleArea(std::vector<Piece>& pieces, double vmax, Fusion fusion, double mass) {
  double total = 0.0, total_area = 0.0;
  for (Piece& p : pieces) {
    p.mass = Density(p.value, vmax, fusion) * p.area_m2;
    total += p.mass;
    total_area += p.area_m2;
  }
  if (!(total > 0.0)) return 0.0;
  // Pieces of density below d_t = ½(1 − mass)·total / total_area hold less than ½(1 − mass) of
  // the mass together, so the denser ones alone exceed the target: in descending order the
  // region is complete before the first of them. Dropping them first is exact and leaves few
  // pieces to select among when the posterior is peaked (most real APs).
  const double d_t = 0.5 * (1.0 - mass) * total / total_area;
  const double v_t = fusion == Fusion::kSum ? d_t : vmax + std::log(d_t);
  const auto kept_end =
      std::partition(pieces.begin(), pieces.end(), [&](const Piece& p) { return p.value >= v_t; });
  // The pieces in descending value until their mass reaches the target, by selection instead
  // of a sort: the denser half of [lo, hi) is selected (nth_element); if the target lies
  // beyond it, it is taken whole and the search goes on in the other half, else in it. O(n)
  // expected; the same pieces as a full sort (ties at the boundary aside).
  const auto greater = [](const Piece& a, const Piece& b) { return a.value > b.value; };
  const double target = mass * total;
  double acc = 0.0, area = 0.0;
  auto lo = pieces.begin(), hi = kept_end;
  while (hi - lo > 32) {
    const auto mid = lo + (hi - lo) / 2;
    std::nth_element(lo, mid, hi, greater);
    double half_mass = 0.0, half_area = 0.0;
    for (auto it = lo; it != mid; ++it) {
      half_mass += it->mass;
      half_area += it->area_m2;
    }
    if (acc + half_mass < target) {
      acc += half_mass;
      area += half_area;
      lo = mid;
    } else {
      hi = mid;
    }
  }
  std::sort(lo, hi, greater);
  for (auto it = lo; it != hi && acc < target; ++it) {
    acc += it->mass;
    area += it->area_m2;
  }
  return area;
}

void FinishCredible(GridEstimate& est, std::vector<Piece>& pieces, Fusion fusion, double mass) {
  est.area95_m2 = CredibleArea(pieces, est.value_max, fusion, mass);
  est.r95_m = std::sqrt(est.area95_m2 / kPi);
}

// The helpers' ring evaluations (a thread_local count, ring_kernel.h), added to the calling
// thread's count when the pool has joined them: declare it before the pool.
class HelperRingEvaluations {
 public:
  ~HelperRingEvaluations() { RingEvaluationCounter() += sum_.load(); }
  std::function<void()> hook() {
    return [this] { sum_ += RingEvaluationCounter(); };
  }

 private:
  std::atomic<unsigned long long> sum_{0};
};

// Threads worth using for a job of about `evaluations` ring evaluations.
int ThreadsFor(const GridEstimatorSettings& s, double evaluations) {
  return evaluations < static_cast<double>(s.min_parallel_evaluations) ? 1 : std::max(s.threads, 1);
}

struct Block {
  int i0, j0, w, h;
  ValueBounds bounds;
};

ValueBounds Bound(const RingSet& rings, const GridSpec& spec, const Block& b) {
  const double cx = spec.res_m * (b.i0 + 0.5 * (b.w - 1));
  const double cy = spec.res_m * (b.j0 + 0.5 * (b.h - 1));
  const double half = 0.5 * spec.res_m * std::hypot(b.w - 1, b.h - 1);
  return BlockBoundsFast(rings, cx, cy, half);
}

// Block sides in cells: top-level blocks, and the largest blocks evaluated cell by cell.
constexpr int kTopCells = 32, kLeafCells = 4;
constexpr std::size_t kLeafCellCount = std::size_t{kLeafCells} * kLeafCells;
// Undecided blocks a window may hold after its first leaf block, per thread (header).
constexpr std::size_t kSpeculativeBlocksPerThread = 4;

enum class Step { kPiece, kLeaf, kSplit };

// What a worker computed for an undecided block: its leaf cells (row-major within the block)
// or its children with their bounds.
struct Outcome {
  std::array<double, kLeafCellCount> cells;
  std::array<Block, 4> children;
  int child_count;
};

// A worker's part for an undecided block: its leaf cells, or its (up to 4) children with their
// bounds.
void Work(const RingSet& rings, const GridSpec& spec, const Block& b, Step step, Outcome& o) {
  if (step == Step::kLeaf) {
    std::array<double, kLeafCellCount> xs, ys;
    std::size_t c = 0;
    for (int j = b.j0; j < b.j0 + b.h; ++j) {
      for (int i = b.i0; i < b.i0 + b.w; ++i, ++c) {
        xs[c] = spec.res_m * i;
        ys[c] = spec.res_m * j;
      }
    }
    EvaluateFastPoints(rings, {xs.data(), c}, {ys.data(), c}, {o.cells.data(), c});
    return;
  }
  const int w1h = (b.w + 1) / 2, h1 = (b.h + 1) / 2;
  const int ws[2] = {w1h, b.w - w1h}, hs[2] = {h1, b.h - h1};
  o.child_count = 0;
  for (int a = 0; a < 2; ++a) {
    for (int c = 0; c < 2; ++c) {
      if (ws[a] <= 0 || hs[c] <= 0) continue;
      Block& child = o.children[static_cast<std::size_t>(o.child_count++)];
      child = {b.i0 + a * w1h, b.j0 + c * h1, ws[a], hs[c], {}};
      child.bounds = Bound(rings, spec, child);
    }
  }
}

struct Leaf {
  std::size_t index;
  double value;
};

// The search's result from its leaves (cells evaluated one by one) and pieces (undivided
// blocks, valued at their centre cells, evaluated here in batches): argmax with the dense tie
// rule (largest value, then smallest row-major index), A and the credible region.
GridEstimate SummariseSearch(const RingSet& rings, const GridSpec& spec,
                             const GridEstimatorSettings& s, ThreadPool& workers,
                             const std::vector<Leaf>& leaves, std::vector<Piece>& pieces,
                             const std::vector<double>& centres_x,
                             const std::vector<double>& centres_y, std::size_t in_cells) {
  GridEstimate est;
  constexpr std::size_t kBatch = 16;
  const std::size_t centres = centres_x.size();
  std::vector<double> centre_values(centres);
  workers.Run((centres + kBatch - 1) / kBatch, [&](std::size_t item) {
    const std::size_t k0 = item * kBatch, n = std::min(kBatch, centres - k0);
    EvaluateFastPoints(rings, {&centres_x[k0], n}, {&centres_y[k0], n}, {&centre_values[k0], n});
  });
  for (std::size_t k = 0; k < centres; ++k) pieces[k].value = centre_values[k];
  if (leaves.empty()) {
    est.reason = "search found no candidate cell (non-finite values)";
    return est;
  }
  const Leaf* best = &leaves.front();
  for (const Leaf& l : leaves) {
    if (l.value > best->value || (l.value == best->value && l.index < best->index)) best = &l;
  }
  est.ok = true;
  est.value_max = best->value;
  est.i = static_cast<int>(best->index % static_cast<std::size_t>(spec.nx));
  est.j = static_cast<int>(best->index / static_cast<std::size_t>(spec.nx));
  est.x_m = spec.X(est.i);
  est.y_m = spec.Y(est.j);
  const double thr = Threshold(est.value_max, rings.fusion, s.a_fraction);
  std::size_t a_cells = in_cells;
  for (const Leaf& l : leaves) {
    if (l.value >= thr) ++a_cells;
    pieces.push_back({l.value, spec.cell_area_m2()});
  }
  est.a_m2 = static_cast<double>(a_cells) * spec.cell_area_m2();
  est.cells_evaluated = leaves.size();
  FinishCredible(est, pieces, rings.fusion, s.credible_mass);
  return est;
}

GridEstimate CoarseToFine(const RingSet& rings, const GridSpec& spec,
                          const GridEstimatorSettings& s, ThreadPool& workers) {
  const Fusion fusion = rings.fusion;
  std::vector<Block> active;
  for (int j0 = 0; j0 < spec.ny; j0 += kTopCells) {
    for (int i0 = 0; i0 < spec.nx; i0 += kTopCells) {
      const int w = std::min(kTopCells, spec.nx - i0), h = std::min(kTopCells, spec.ny - j0);
      active.push_back({i0, j0, w, h, {}});
    }
  }
  workers.Run(active.size(),
              [&](std::size_t k) { active[k].bounds = Bound(rings, spec, active[k]); });
  std::vector<Leaf> leaves;
  std::vector<Piece> pieces;                 // undivided blocks; values filled in after the search
  std::vector<double> centres_x, centres_y;  // of pieces
  std::size_t in_cells = 0;
  double best_lower = -std::numeric_limits<double>::infinity();
  double leaf_max = -std::numeric_limits<double>::infinity();
  // The one-thread decision for block b under the proven lower bound `lower` of the maximum:
  // discard it (out), count it whole into A (in), or work on it. Both out and in can only
  // switch on as `lower` rises.
  const auto decide = [&](const Block& b, double lower, double in_threshold, bool& in) {
    const bool out = b.bounds.upper < Threshold(lower, fusion, s.a_fraction);
    in = b.bounds.lower >= in_threshold && b.bounds.upper < lower;
    if (out || in) return Step::kPiece;
    return b.w <= kLeafCells && b.h <= kLeafCells ? Step::kLeaf : Step::kSplit;
  };
  const std::size_t speculation =
      workers.threads() > 1
          ? kSpeculativeBlocksPerThread * static_cast<std::size_t>(workers.threads())
          : 0;
  std::vector<Block> next;
  std::vector<Step> steps;
  std::vector<std::size_t> undecided;
  std::vector<Outcome> outcomes;
  while (!active.empty()) {
    double upper_max = leaf_max;
    for (const Block& b : active) {
      best_lower = std::max(best_lower, b.bounds.lower);
      upper_max = std::max(upper_max, b.bounds.upper);
    }
    const double in_threshold = Threshold(upper_max, fusion, s.a_fraction);
    next.clear();
    for (std::size_t w0 = 0; w0 < active.size();) {
      // The window [w0, w1), classified under the bound at its start.
      const double window_lower = best_lower;
      std::size_t w1 = w0, after_leaf = 0;
      bool leaf_seen = false;
      steps.clear();
      undecided.clear();
      for (; w1 < active.size(); ++w1) {
        bool in = false;
        const Step step = decide(active[w1], window_lower, in_threshold, in);
        if (step != Step::kPiece) {
          if (leaf_seen && after_leaf++ == speculation) break;
          leaf_seen = leaf_seen || step == Step::kLeaf;
          undecided.push_back(w1);
        }
        steps.push_back(step);
      }
      outcomes.resize(undecided.size());
      workers.Run(undecided.size(), [&](std::size_t u) {
        Work(rings, spec, active[undecided[u]], steps[undecided[u] - w0], outcomes[u]);
      });
      // Replay of the one-thread decisions, in order, with the running bound. A block that
      // is still undecided was undecided under the (lower) window bound, so its outcome is
      // there (and of the same kind: leaf or split depends on its size only).
      std::size_t u = 0;
      for (std::size_t k = w0; k < w1; ++k) {
        const Block& b = active[k];
        const Outcome* o = steps[k - w0] != Step::kPiece ? &outcomes[u++] : nullptr;
        bool in = false;
        const Step step = decide(b, best_lower, in_threshold, in);
        if (step == Step::kPiece) {
          if (in) in_cells += static_cast<std::size_t>(b.w) * static_cast<std::size_t>(b.h);
          const int centre_i = b.i0 + (b.w - 1) / 2;  // the block's middle cell (integers)
          const int centre_j = b.j0 + (b.h - 1) / 2;
          centres_x.push_back(spec.res_m * centre_i);
          centres_y.push_back(spec.res_m * centre_j);
          pieces.push_back({0.0, spec.cell_area_m2() * b.w * b.h});
          continue;
        }
        assert(o != nullptr);
        if (step == Step::kLeaf) {
          std::size_t c = 0;
          for (int j = b.j0; j < b.j0 + b.h; ++j) {
            for (int i = b.i0; i < b.i0 + b.w; ++i) {
              const double v = o->cells[c++];
              leaves.push_back({static_cast<std::size_t>(j) * static_cast<std::size_t>(spec.nx) +
                                    static_cast<std::size_t>(i),
                                v});
              leaf_max = std::max(leaf_max, v);
              best_lower = std::max(best_lower, v);
            }
          }
          continue;
        }
        for (int c = 0; c < o->child_count; ++c) {
          next.push_back(o->children[static_cast<std::size_t>(c)]);
        }
      }
      w0 = w1;
    }
    std::swap(active, next);
  }
  return SummariseSearch(rings, spec, s, workers, leaves, pieces, centres_x, centres_y, in_cells);
}

}  // namespace

void GridEstimatorSettings::Validate() const {
  rings.Validate();
  if (!(res_m > 0.0) || !std::isfinite(res_m)) throw std::invalid_argument("res must be > 0 m");
  if (!(margin_m >= 0.0) || !std::isfinite(margin_m)) {
    throw std::invalid_argument("margin must be >= 0 m");
  }
  if (!(a_fraction > 0.0 && a_fraction < 1.0)) {
    throw std::invalid_argument("A fraction must be in (0, 1)");
  }
  if (!(credible_mass > 0.0 && credible_mass < 1.0)) {
    throw std::invalid_argument("credible mass must be in (0, 1)");
  }
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
}

GridEstimate SummariseGrid(Grid grid, Fusion fusion, double a_fraction, double credible_mass) {
  GridEstimate est;
  if (grid.values.empty()) {
    est.reason = "empty grid";
    return est;
  }
  std::size_t best = 0;
  for (std::size_t k = 1; k < grid.values.size(); ++k) {
    if (grid.values[k] > grid.values[best]) best = k;
  }
  if (!std::isfinite(grid.values[best])) {
    est.reason = "non-finite grid values";
    return est;
  }
  const GridSpec& spec = grid.spec;
  est.ok = true;
  est.value_max = grid.values[best];
  est.i = static_cast<int>(best % static_cast<std::size_t>(spec.nx));
  est.j = static_cast<int>(best / static_cast<std::size_t>(spec.nx));
  est.x_m = spec.X(est.i);
  est.y_m = spec.Y(est.j);
  const double thr = Threshold(est.value_max, fusion, a_fraction);
  std::vector<Piece> pieces;
  pieces.reserve(grid.values.size());
  std::size_t a_cells = 0;
  for (double v : grid.values) {
    if (v >= thr) ++a_cells;
    pieces.push_back({v, spec.cell_area_m2()});
  }
  est.a_m2 = static_cast<double>(a_cells) * spec.cell_area_m2();
  est.cells_evaluated = grid.values.size();
  FinishCredible(est, pieces, fusion, credible_mass);
  est.grid = std::move(grid);
  return est;
}

GridEstimate EstimateOnGrid(std::span<const Measurement> measurements,
                            const GridEstimatorSettings& settings) {
  return EstimateOnGrid(ToReadings(measurements), settings);
}

GridEstimate EstimateOnGrid(std::span<const Reading> measurements,
                            const GridEstimatorSettings& settings) {
  GridEstimate est;
  if (measurements.empty()) {
    est.reason = "no measurements";
    return est;
  }
  const GridSpec spec = MakeGridSpec(BoundingBox(measurements), settings.margin_m, settings.res_m,
                                     settings.max_cells);
  if (spec.empty()) {
    est.reason = "grid larger than the cell limit (measurements spread too widely)";
    return est;
  }
  const RingSet rings = BuildRings(measurements, settings.rings, spec.x0_m, spec.y0_m);
  GridSearch mode = settings.search;
  if (settings.keep_grid && mode == GridSearch::kCoarseToFine) mode = GridSearch::kDenseFast;
  const double dense_evaluations =
      static_cast<double>(spec.size()) * static_cast<double>(rings.padded());
  if (mode == GridSearch::kCoarseToFine) {
    HelperRingEvaluations helper_evaluations;
    GridEstimate c2f;
    {
      ThreadPool workers(ThreadsFor(settings, dense_evaluations / 32.0), helper_evaluations.hook());
      c2f = CoarseToFine(rings, spec, settings, workers);
      c2f.threads_used = workers.started();
    }
    return c2f;
  }
  Grid grid;
  grid.spec = spec;
  grid.values.assign(spec.size(), 0.0);
  HelperRingEvaluations helper_evaluations;
  ThreadPool workers(ThreadsFor(settings, dense_evaluations), helper_evaluations.hook());
  // One row per item: every cell is written by exactly one thread, and its value does not
  // depend on which.
  if (mode == GridSearch::kDenseReference) {
    workers.Run(static_cast<std::size_t>(spec.ny), [&](std::size_t j) {
      EvaluateRowsReference(rings, spec, static_cast<int>(j), static_cast<int>(j) + 1, grid.values);
    });
  } else {
    workers.Run(static_cast<std::size_t>(spec.ny), [&](std::size_t j) {
      AccumulateRegionFast(rings, spec, 0, spec.nx, static_cast<int>(j), static_cast<int>(j) + 1,
                           grid.values);
    });
  }
  GridEstimate dense = SummariseGrid(std::move(grid), settings.rings.fusion, settings.a_fraction,
                                     settings.credible_mass);
  dense.threads_used = workers.started();
  return dense;
}

}  // namespace apmap::locate
