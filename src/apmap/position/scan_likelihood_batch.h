// ScanLogLikelihood (scan_likelihood.h) at many candidate positions at once, for LocateScan's
// cells: the same model, the same terms and, per position, the same summation order, written as
// loops over blocks of kBlock positions that the compiler vectorises (one term against kBlock
// positions per step; on x86-64 Linux AVX-512 and AVX2+FMA clones are picked at run time, as in
// locate/ring_kernel.cc). What differs from ScanLogLikelihood is only how the transcendental
// functions are computed:
//   log x: x = 2^e m, m in [√½, √2); log m = 2 atanh(s), s = (m − 1)/(m + 1), |s| ≤ 0.1716, by
//          its Taylor series to s²¹ (truncation < 1e-18 relative); e ln 2 in two parts.
//   e^x:   x = n ln 2 + r, |r| ≤ ln 2 / 2, e^r by its Taylor series to r¹³ (< 1e-17 relative),
//          2^n built in the exponent bits; x clamped to [−700, 700] (the callers' x lie in
//          [−40, 36]).
//   log(1 + y) for y = e^(lo − hi) in (0, 1]: log of the rounded 1 + y, an absolute error
//          ≤ 2e-16, which is what a sum of log-likelihoods needs.
//   log P(miss) = log(q + (1 − q) ½ erfc u) on u in [−6, 6]: Chebyshev interpolation of degree
//          6 on 384 intervals of 1/32, tabulated from std::erfc for the model's q (absolute
//          error seen ≤ 1.4e-15 for q = 0.2, 8e-15 for q = 0.01, 2.6e-13 for q = 1e-6; a smaller
//          q steepens the step and costs accuracy; 7 coefficients looked up per value, fewer
//          than degree 9 on 96 intervals, which was 4 % slower); u > 6 gives log q, as
//          ScanLogLikelihood; u < −6 gives 0 (the exact value is > −1e-17).
// log and e^x are within a few units in the last place of libm's, so each position's
// log-likelihood agrees with ScanLogLikelihood to ~1e-13 of the sum of its terms' magnitudes
// (tests/position/scan_likelihood_batch_test.cc: ≤ 6e-13 absolute on sums of ~180 terms of
// magnitude ~500, checked at 1e-11).
// Each position's value does not depend on the other positions of the call, nor on where it
// falls in its block.
//
// The argument of log is clamped to the smallest normal double (reachable only with h = 0 and an
// AP without position uncertainty exactly at a cell centre, where ScanLogLikelihood gives ±inf).
//
// Speed (bench/position_benchmark.cc, docs/performance.md): a mall-map fix, 840–1 020 cells ×
// ~180 terms (~116 heard, 64 unheard), in ~1.15 ms, ~7 ns per term and position (the three
// heard passes, or the unheard one), against ~40 ns with ScanLogLikelihood's libm calls.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "apmap/position/scan_likelihood.h"

namespace apmap::position {

class ScanLikelihoodBatch {
 public:
  static constexpr std::size_t kBlock = 16;   // positions evaluated together
  static constexpr int kMissIntervals = 384;  // of the log P(miss) table over u in [−6, 6]
  static constexpr int kMissDegree = 6;

  explicit ScanLikelihoodBatch(const ScanLikelihoodModel& model);

  // Room for heard and unheard terms, so that SetTerms within these sizes allocates nothing.
  void Reserve(std::size_t heard, std::size_t unheard);
  // The terms of one scan on one candidate floor (as for ScanLogLikelihood), copied.
  void SetTerms(std::span<const RingTerm> heard, std::span<const RingTerm> unheard);
  // ll_out[k] = log L(scan | x_m[k], y_m[k]) for k < x_m.size() (y_m and ll_out at least as
  // long). Allocates nothing once Reserve covered the terms.
  void Evaluate(std::span<const double> x_m, std::span<const double> y_m, std::span<double> ll_out);

  // log(q + (1 − q) ½ erfc u) from the table (for tests).
  double MissLog(double u) const;

  // The terms as structure of arrays (public for the kernel functions in the .cc).
  struct Terms {
    std::vector<double> x, y, c, log_scale, s2_vp, k_vp, var_fixed, var_pos, vertical2, rssi,
        weight;
    void Clear();
    void Reserve(std::size_t n);
    void Add(const RingTerm& t);
    std::size_t size() const { return x.size(); }
  };

 private:
  ScanLikelihoodModel model_;
  // Chebyshev coefficients of log P(miss), coefficient m of interval j at m · kMissIntervals + j.
  std::array<double, std::size_t{kMissDegree + 1} * kMissIntervals> miss_table_{};
  double log_miss_q_ = 0.0;
  Terms heard_, unheard_;
  std::vector<double> mu_, inv_var_, a0_;  // per heard term × kBlock positions: μ, 1/σ², a0
};

}  // namespace apmap::position
