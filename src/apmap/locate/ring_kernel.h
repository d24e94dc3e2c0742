// Evaluating the ring sum / log-likelihood (rings.h) on cells and bounding it on blocks.
//
// Reference: double precision, std::exp, every ring on every cell, no truncation — the thesis
// algorithm written plainly, kept for tests.
// Fast: float, a polynomial exp (Cephes-style range reduction, relative error < 3e-7 on
// [−87, 0]) and the kσ ring truncation, written as plain loops over the padded ring arrays
// that GCC/Clang vectorise (compiled with -fno-math-errno; on x86-64 Linux an extra
// x86-64-v3 (AVX2+FMA) clone is selected at run time, other targets use the portable build).
// Per cell, rings are summed in 8 float lanes per chunk of 256 rings and the chunk sums in
// double, so the rounding error is ≤ ~1e-6 of Σ|terms| for any number of rings.
//
// Block bounds: for a block whose cells lie within h of its centre, each cell's distance to
// ring k lies in [r − h, r + h], so |Δd| lies in a known interval; taking the smallest and
// largest |Δd| of that interval per ring bounds every cell's value from above and below (with
// truncation applied consistently, and a stated slack for float rounding). This is what makes
// the coarse-to-fine search of grid_search.h exact.
#pragma once

#include <span>
#include <vector>

#include "apmap/locate/grid.h"
#include "apmap/locate/rings.h"

namespace apmap::locate {

// Value at a point given relative to rings.ref (no truncation, double).
double EvaluateReference(const RingSet& rings, double x_rel_m, double y_rel_m);
// Dense reference grid (values resized to spec.size()).
void EvaluateGridReference(const RingSet& rings, const GridSpec& spec, std::vector<double>& values);
// Reference values of the rows [j0, j1) of spec written into values (already spec.size());
// other rows are not touched, so disjoint row ranges may be filled from different threads.
void EvaluateRowsReference(const RingSet& rings, const GridSpec& spec, int j0, int j1,
                           std::vector<double>& values);

// Fast value at a point relative to rings.ref.
double EvaluateFast(const RingSet& rings, double x_rel_m, double y_rel_m);
// Fast values at points relative to rings.ref (out[p] for (x[p], y[p]); the shortest of the
// three spans sets the count). Each out[p] is bit-identical to EvaluateFast at that point —
// same terms, same summation order, EvaluateFast is this with one point — but every chunk
// of rings is loaded once for all points, so a ring set larger than the cache (100 000
// rings are 2 MB) is read once per batch instead of once per cell: 0.73 instead of 0.85 ns
// per ring and point for 100 000 rings in batches of 16 (thesis sum, this 2-core box).
void EvaluateFastPoints(const RingSet& rings, std::span<const double> x_rel_m,
                        std::span<const double> y_rel_m, std::span<double> out);
// Adds the fast values of the cells [i0, i1) × [j0, j1) of spec into values (spec.size());
// only those cells are touched (disjoint regions may be filled from different threads).
void AccumulateRegionFast(const RingSet& rings, const GridSpec& spec, int i0, int i1, int j0,
                          int j1, std::vector<double>& values);

struct ValueBounds {
  double lower = 0.0;  // every cell of the block has a fast value ≥ lower
  double upper = 0.0;  // … and ≤ upper (both already include the rounding slack)
};
// Bounds over all points within half_diagonal_m of (cx, cy) (relative to rings.ref).
ValueBounds BlockBoundsFast(const RingSet& rings, double cx_rel_m, double cy_rel_m,
                            double half_diagonal_m);

// Number of ring evaluations done by the fast functions of this thread (for benchmarks).
// EstimateOnGrid adds the evaluations of its worker threads to the calling thread's count.
unsigned long long& RingEvaluationCounter();

}  // namespace apmap::locate
