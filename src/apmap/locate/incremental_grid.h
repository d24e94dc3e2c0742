// An AP's grid that absorbs new measurements without recomputing the old ones: both the
// thesis sum G = Σ_k p(k) and the log-likelihood L = Σ_k ℓ(k) are additive over measurements,
// so Add() only evaluates the new rings (fast kernel, ring_kernel.h) on every cell.
// When new measurements move the extent (bbox + margin), the grid grows on the same res
// lattice: old cells keep their values, and only the cells that are new are filled with the
// old measurements' rings (which is why the measurements are kept). The result equals the
// batch dense-fast grid up to float summation order (≤ 1e-6 of the maximum; tested).
#pragma once

#include <span>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/locate/grid.h"
#include "apmap/locate/grid_estimator.h"
#include "apmap/locate/reading.h"

namespace apmap::locate {

class IncrementalGrid {
 public:
  // settings.rings.fusion selects sum or log-likelihood; throws std::invalid_argument for
  // invalid settings.
  explicit IncrementalGrid(const GridEstimatorSettings& settings);

  // Adds usable measurements (see hygiene.h: finite, RSSI < 0 dBm). Returns false (and adds
  // nothing) when the grown grid would exceed settings.max_cells.
  bool Add(std::span<const Measurement> measurements);

  const Grid& grid() const { return grid_; }
  std::size_t count() const { return kept_.size(); }
  // Cell, A and credible region of the current grid (ok = false before any measurement).
  GridEstimate Estimate() const;

 private:
  GridEstimatorSettings settings_;
  Grid grid_;
  Box box_;
  std::vector<Reading> kept_;
};

}  // namespace apmap::locate
