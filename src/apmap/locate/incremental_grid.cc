#include "apmap/locate/incremental_grid.h"

#include <algorithm>
#include <cmath>

#include "apmap/locate/ring_kernel.h"
#include "apmap/locate/rings.h"

namespace apmap::locate {

IncrementalGrid::IncrementalGrid(const GridEstimatorSettings& settings) : settings_(settings) {
  settings_.Validate();
}

bool IncrementalGrid::Add(std::span<const Measurement> added) {
  if (added.empty()) return true;
  const std::vector<Reading> measurements = ToReadings(added);
  Box box = BoundingBox(measurements);
  if (!kept_.empty()) {
    box.min_x_m = std::min(box.min_x_m, box_.min_x_m);
    box.min_y_m = std::min(box.min_y_m, box_.min_y_m);
    box.max_x_m = std::max(box.max_x_m, box_.max_x_m);
    box.max_y_m = std::max(box.max_y_m, box_.max_y_m);
  }
  const GridSpec spec = MakeGridSpec(box, settings_.margin_m, settings_.res_m, settings_.max_cells);
  if (spec.empty()) return false;
  const GridSpec& old = grid_.spec;
  const bool grown = kept_.empty() || spec.nx != old.nx || spec.ny != old.ny ||
                     spec.x0_m != old.x0_m || spec.y0_m != old.y0_m;
  if (grown) {
    Grid next;
    next.spec = spec;
    next.values.assign(spec.size(), 0.0);
    // Old cells move by whole cells (same lattice: both origins are multiples of res).
    const int di = static_cast<int>(std::lround((old.x0_m - spec.x0_m) / spec.res_m));
    const int dj = static_cast<int>(std::lround((old.y0_m - spec.y0_m) / spec.res_m));
    for (int j = 0; j < old.ny; ++j) {
      for (int i = 0; i < old.nx; ++i) {
        next.values[static_cast<std::size_t>(j + dj) * static_cast<std::size_t>(spec.nx) +
                    static_cast<std::size_t>(i + di)] =
            grid_.values[static_cast<std::size_t>(j) * static_cast<std::size_t>(old.nx) +
                         static_cast<std::size_t>(i)];
      }
    }
    if (!kept_.empty()) {
      // The old rings on the new cells only: rows below/above the old block (full width),
      // and the columns left/right of it within its rows.
      const RingSet rings = BuildRings(kept_, settings_.rings, spec.x0_m, spec.y0_m);
      AccumulateRegionFast(rings, spec, 0, spec.nx, 0, dj, next.values);
      AccumulateRegionFast(rings, spec, 0, spec.nx, dj + old.ny, spec.ny, next.values);
      AccumulateRegionFast(rings, spec, 0, di, dj, dj + old.ny, next.values);
      AccumulateRegionFast(rings, spec, di + old.nx, spec.nx, dj, dj + old.ny, next.values);
    }
    grid_ = std::move(next);
  }
  const RingSet fresh = BuildRings(measurements, settings_.rings, spec.x0_m, spec.y0_m);
  AccumulateRegionFast(fresh, spec, 0, spec.nx, 0, spec.ny, grid_.values);
  kept_.insert(kept_.end(), measurements.begin(), measurements.end());
  box_ = box;
  return true;
}

GridEstimate IncrementalGrid::Estimate() const {
  if (kept_.empty()) {
    GridEstimate est;
    est.reason = "no measurements";
    return est;
  }
  return SummariseGrid(grid_, settings_.rings.fusion, settings_.a_fraction,
                       settings_.credible_mass);
}

}  // namespace apmap::locate
