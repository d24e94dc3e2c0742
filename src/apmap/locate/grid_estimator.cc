#include "apmap/locate/grid_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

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
};

double CredibleArea(std::vector<Piece>& pieces, double vmax, Fusion fusion, double mass) {
  double total = 0.0;
  for (const Piece& p : pieces) total += Density(p.value, vmax, fusion) * p.area_m2;
  if (!(total > 0.0)) return 0.0;
  std::sort(pieces.begin(), pieces.end(),
            [](const Piece& a, const Piece& b) { return a.value > b.value; });
  double acc = 0.0, area = 0.0;
  for (const Piece& p : pieces) {
    acc += Density(p.value, vmax, fusion) * p.area_m2;
    area += p.area_m2;
    if (acc >= mass * total) break;
  }
  return area;
}

void FinishCredible(GridEstimate& est, std::vector<Piece>& pieces, Fusion fusion, double mass) {
  est.area95_m2 = CredibleArea(pieces, est.value_max, fusion, mass);
  est.r95_m = std::sqrt(est.area95_m2 / kPi);
}

struct Block {
  int i0, j0, w, h;
  ValueBounds bounds;
};

ValueBounds Bound(const RingSet& rings, const GridSpec& spec, int i0, int j0, int w, int h) {
  const double cx = spec.res_m * (i0 + 0.5 * (w - 1));
  const double cy = spec.res_m * (j0 + 0.5 * (h - 1));
  const double half = 0.5 * spec.res_m * std::hypot(w - 1, h - 1);
  return BlockBoundsFast(rings, cx, cy, half);
}

GridEstimate CoarseToFine(const RingSet& rings, const GridSpec& spec,
                          const GridEstimatorSettings& s) {
  constexpr int kTop = 32, kLeaf = 4;
  const Fusion fusion = rings.fusion;
  GridEstimate est;
  std::vector<Block> active;
  for (int j0 = 0; j0 < spec.ny; j0 += kTop) {
    for (int i0 = 0; i0 < spec.nx; i0 += kTop) {
      const int w = std::min(kTop, spec.nx - i0), h = std::min(kTop, spec.ny - j0);
      active.push_back({i0, j0, w, h, Bound(rings, spec, i0, j0, w, h)});
    }
  }
  struct Leaf {
    std::size_t index;
    double value;
  };
  std::vector<Leaf> leaves;
  std::vector<Piece> pieces;
  std::size_t in_cells = 0;
  double best_lower = -std::numeric_limits<double>::infinity();
  double leaf_max = -std::numeric_limits<double>::infinity();
  std::vector<Block> next;
  while (!active.empty()) {
    double upper_max = leaf_max;
    for (const Block& b : active) {
      best_lower = std::max(best_lower, b.bounds.lower);
      upper_max = std::max(upper_max, b.bounds.upper);
    }
    const double in_threshold = Threshold(upper_max, fusion, s.a_fraction);
    next.clear();
    for (const Block& b : active) {
      const bool out = b.bounds.upper < Threshold(best_lower, fusion, s.a_fraction);
      const bool in = b.bounds.lower >= in_threshold && b.bounds.upper < best_lower;
      if (out || in) {
        if (in) in_cells += static_cast<std::size_t>(b.w) * static_cast<std::size_t>(b.h);
        const double cx = spec.res_m * (b.i0 + (b.w - 1) / 2);
        const double cy = spec.res_m * (b.j0 + (b.h - 1) / 2);
        pieces.push_back({EvaluateFast(rings, cx, cy), spec.cell_area_m2() * b.w * b.h});
        continue;
      }
      if (b.w <= kLeaf && b.h <= kLeaf) {
        for (int j = b.j0; j < b.j0 + b.h; ++j) {
          for (int i = b.i0; i < b.i0 + b.w; ++i) {
            const double v = EvaluateFast(rings, spec.res_m * i, spec.res_m * j);
            leaves.push_back({static_cast<std::size_t>(j) * static_cast<std::size_t>(spec.nx) +
                                  static_cast<std::size_t>(i),
                              v});
            leaf_max = std::max(leaf_max, v);
            best_lower = std::max(best_lower, v);
          }
        }
        continue;
      }
      const int w1 = (b.w + 1) / 2, h1 = (b.h + 1) / 2;
      const int ws[2] = {w1, b.w - w1}, hs[2] = {h1, b.h - h1};
      for (int a = 0; a < 2; ++a) {
        for (int c = 0; c < 2; ++c) {
          if (ws[a] <= 0 || hs[c] <= 0) continue;
          const int i0 = b.i0 + a * w1, j0 = b.j0 + c * h1;
          next.push_back({i0, j0, ws[a], hs[c], Bound(rings, spec, i0, j0, ws[a], hs[c])});
        }
      }
    }
    std::swap(active, next);
  }
  if (leaves.empty()) {
    est.failure = "search found no candidate cell (non-finite values)";
    return est;
  }
  // Argmax with the dense tie rule: largest value, then smallest row-major index.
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
  const double thr = Threshold(est.value_max, fusion, s.a_fraction);
  std::size_t a_cells = in_cells;
  for (const Leaf& l : leaves) {
    if (l.value >= thr) ++a_cells;
    pieces.push_back({l.value, spec.cell_area_m2()});
  }
  est.a_m2 = static_cast<double>(a_cells) * spec.cell_area_m2();
  est.cells_evaluated = leaves.size();
  FinishCredible(est, pieces, fusion, s.credible_mass);
  return est;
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
}

GridEstimate SummariseGrid(Grid grid, Fusion fusion, double a_fraction, double credible_mass) {
  GridEstimate est;
  if (grid.values.empty()) {
    est.failure = "empty grid";
    return est;
  }
  std::size_t best = 0;
  for (std::size_t k = 1; k < grid.values.size(); ++k) {
    if (grid.values[k] > grid.values[best]) best = k;
  }
  if (!std::isfinite(grid.values[best])) {
    est.failure = "non-finite grid values";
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
  GridEstimate est;
  if (measurements.empty()) {
    est.failure = "no measurements";
    return est;
  }
  const GridSpec spec = MakeGridSpec(BoundingBox(measurements), settings.margin_m, settings.res_m,
                                     settings.max_cells);
  if (spec.empty()) {
    est.failure = "grid larger than the cell limit (measurements spread too widely)";
    return est;
  }
  const RingSet rings = BuildRings(measurements, settings.rings, spec.x0_m, spec.y0_m);
  GridSearch mode = settings.search;
  if (settings.keep_grid && mode == GridSearch::kCoarseToFine) mode = GridSearch::kDenseFast;
  if (mode == GridSearch::kCoarseToFine) return CoarseToFine(rings, spec, settings);
  Grid grid;
  grid.spec = spec;
  if (mode == GridSearch::kDenseReference) {
    EvaluateGridReference(rings, spec, grid.values);
  } else {
    grid.values.assign(spec.size(), 0.0);
    AccumulateRegionFast(rings, spec, 0, spec.nx, 0, spec.ny, grid.values);
  }
  return SummariseGrid(std::move(grid), settings.rings.fusion, settings.a_fraction,
                       settings.credible_mass);
}

}  // namespace apmap::locate
