// The thesis AP estimator (§9.3.2, §10.1.3) and its log-likelihood variant on a grid:
// rings (rings.h) are accumulated on the cells of a grid (grid.h); the estimate is the cell of
// highest value, and the thesis' certainty measure A (§10.2.1) is the total area of the cells
// whose probability is at least 75 % of the maximum (kSum: G ≥ 0.75·max G; kLogLikelihood:
// exp(L − max L) ≥ 0.75).
//
// Besides A, the 95 % credible region of the normalised posterior (kSum: G itself as the
// thesis treats it, kLogLikelihood: exp(L)) is reported as an area and the radius of the disc
// of that area — the smallest set of cells holding 95 % of the mass.
//
// Three evaluation modes give the same cell and A (tests/locate/grid_estimator_test.cc):
//   kDenseReference  double, every ring on every cell (the plain thesis algorithm);
//   kDenseFast       the fast float kernel (ring_kernel.h) on every cell;
//   kCoarseToFine    branch and bound on square blocks (32 → 16 → 8 → 4 cells): a block is
//                    discarded when the upper bound of its values is below 75 % of a proven
//                    lower bound of the maximum (so it holds neither the argmax nor an A cell),
//                    counted whole into A when its lower bound is at least 75 % of a proven
//                    upper bound of the maximum and it cannot hold the argmax, and split
//                    otherwise; blocks of ≤ 4×4 cells are evaluated cell by cell.
//                    Guarantee: the returned cell and A are exactly those of kDenseFast (the
//                    bounds are conservative including float rounding, see ring_kernel.h);
//                    kDenseFast differs from kDenseReference by ≤ 1e-4 of the maximum, so the
//                    cells can differ only where two values tie to within that tolerance.
//                    The credible region here uses the centre value of each undivided block
//                    (midpoint rule), so area95 is approximate in this mode (not A or the cell).
//
// Threads (settings.threads): one grid can be evaluated by several threads, and every result
// field is bit-identical for every thread count (tests/locate/grid_threads_test.cc). Each
// cell value, block bound and block-centre value is a pure function of its position (also
// when evaluated in a batch, ring_kernel.h), computed by one thread into its own slot; what
// combines them (argmax with its tie rule, A, the credible region, the branch-and-bound
// decisions) runs on the calling thread in the order of the one-thread code.
//   Dense modes: rows are handed out to the threads.
//   kCoarseToFine: the blocks of one level are worked on in windows. Within a level the
//   proven lower bound of the maximum only rises (leaf cells raise it), and a block
//   discarded or counted in under a lower bound stays so under any higher one. So a window
//   is classified under the bound at its start, its undecided blocks are split (four child
//   bounds) or evaluated (leaf cells) in parallel, and then the one-thread decisions are
//   replayed in order with the exact running bound, using those results. A block that the
//   replay discards after all was worked on in vain (speculation); a window holds at most
//   4 × threads undecided blocks after its first leaf, which bounds that waste, and with one
//   thread a window ends before any speculative block, i.e. the plain serial algorithm.
//   Block-centre values (which feed only the credible region) are evaluated at the end.
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "apmap/core/measurement.h"
#include "apmap/locate/grid.h"
#include "apmap/locate/rings.h"

namespace apmap::locate {

enum class GridSearch { kCoarseToFine, kDenseFast, kDenseReference };

struct GridEstimatorSettings {
  RingSettings rings;
  double res_m = 0.5;           // cell side, m, > 0 (thesis: grid of the local frame)
  double margin_m = 30.0;       // grid = bbox of the AP's measurements + margin, m, ≥ 0
  double a_fraction = 0.75;     // A threshold, fraction of the maximum probability, (0, 1)
  double credible_mass = 0.95;  // credible-region mass, (0, 1)
  GridSearch search = GridSearch::kCoarseToFine;
  bool keep_grid = false;              // also return the full grid (heatmaps); forces kDenseFast
                                       // unless kDenseReference is asked for
  std::size_t max_cells = 40'000'000;  // refuse larger grids (≈ 2000 × 2000 m at 0.5 m)
  // Threads for this one grid, ≥ 1, the calling thread included (threads above the number
  // of cores only add overhead). Results do not depend on it (see "Threads" above).
  int threads = 1;
  // Expected ring evaluations below which the grid is evaluated on the calling thread alone
  // and no thread is started, whatever threads says: cells × rings in the dense modes,
  // cells × rings / 32 in kCoarseToFine (what it evaluates with the thesis sum for an AP
  // heard within 80 m on a 0.5 m grid, for 2 000 and for 100 000 measurements alike; 1/125
  // with the log-likelihood, 1/6–1/40 on small grids). The default, 2^24 ≈ 1.7·10⁷, is
  // ≈ 10 ms on one core at the kernel's ≈ 1.7·10⁹ evaluations/s, against 10–100 µs to start
  // and join a thread (measured here) plus a hand-over per level and window — a campus
  // AP of 2 000 measurements (1.2·10⁷) stays on one thread, one of 100 000 (6·10⁸) does not.
  // 0 forces the threads (tests).
  std::size_t min_parallel_evaluations = std::size_t{1} << 24;

  void Validate() const;  // throws std::invalid_argument
};

struct GridEstimate {
  bool ok = false;
  std::string reason;  // why not ok (no measurements, grid too large)
  double x_m = 0.0, y_m = 0.0;
  int i = 0, j = 0;                 // the cell
  double value_max = 0.0;           // G or L at the cell
  double a_m2 = 0.0;                // thesis A
  double area95_m2 = 0.0;           // credible region area
  double r95_m = 0.0;               // sqrt(area95/π)
  std::size_t cells_evaluated = 0;  // cells evaluated exactly (all cells in dense modes)
  int threads_used = 1;             // threads that evaluated the grid (1 below the threshold)
  Grid grid;                        // filled when keep_grid (or a dense mode)
};

// Never throws for bad data (returns ok = false); settings must be valid.
GridEstimate EstimateOnGrid(std::span<const Reading> readings,
                            const GridEstimatorSettings& settings);
GridEstimate EstimateOnGrid(std::span<const Measurement> measurements,
                            const GridEstimatorSettings& settings);  // converted (reading.h)

// Summary (cell, A, credible region) of a full grid, as EstimateOnGrid computes it.
GridEstimate SummariseGrid(Grid grid, Fusion fusion, double a_fraction, double credible_mass);

}  // namespace apmap::locate
