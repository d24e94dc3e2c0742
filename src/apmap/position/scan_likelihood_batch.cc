#include "apmap/position/scan_likelihood_batch.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

// Function multi-versioning as in locate/ring_kernel.cc: AVX-512 and AVX2+FMA clones next to
// the portable one, chosen at load time (x86-64 Linux, GCC ≥ 11 or Clang ≥ 14); not in
// sanitizer builds (the clones' resolvers run before the sanitizer runtime is set up).
#if defined(__x86_64__) && defined(__linux__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(__SANITIZE_THREAD__) && (defined(__clang__) || (defined(__GNUC__) && __GNUC__ >= 11))
#define APMAP_SCAN_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define APMAP_SCAN_CLONES
#endif

namespace apmap::position {
namespace {

constexpr std::size_t kB = ScanLikelihoodBatch::kBlock;
constexpr int kIntervals = ScanLikelihoodBatch::kMissIntervals;
constexpr int kDegree = ScanLikelihoodBatch::kMissDegree;
constexpr double kMissLo = -6.0, kMissHi = 6.0;
constexpr double kMissWidth = (kMissHi - kMissLo) / kIntervals;
constexpr double kLog2Pi = 1.8378770664093453;
constexpr double kNegligible = 36.0;  // as ScanLogLikelihood: e^−36 < 1e-15 relative
constexpr double kLn10 = 2.302585092994046;

// ln 2 = kLn2Hi + kLn2Lo, kLn2Hi with 20 significant bits (n · kLn2Hi exact for |n| < 2^33).
constexpr double kLn2Hi = 0x1.62e42p-1;
constexpr double kLn2Lo = 4.7493250390316726e-07;
constexpr double kLog2E = 1.4426950408889634;
constexpr double kSqrt2 = 1.4142135623730951;
constexpr double kTwo52 = 4503599627370496.0;       // 2^52
constexpr double kRoundShift = 6755399441055744.0;  // 1.5 · 2^52: x + it rounds x to an integer
constexpr double kMinNormal = 2.2250738585072014e-308;

// e^x, x in [−700, 700] after clamping (see the header).
[[gnu::always_inline]] inline double Exp(double x) {
  x = std::min(std::max(x, -700.0), 700.0);
  const double shifted = x * kLog2E + kRoundShift;
  const double n = shifted - kRoundShift;
  const double r = (x - n * kLn2Hi) - n * kLn2Lo;
  // Taylor series of e^r to r^13, Horner (coefficients 1/k!).
  double p = 1.0 / 6227020800.0;
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // The low bits of shifted hold n; n + 1023 in the exponent field is 2^n (|n| ≤ 1010 here).
  const std::uint64_t scale_bits = (std::bit_cast<std::uint64_t>(shifted) + 1023u) << 52;
  return p * std::bit_cast<double>(scale_bits);
}

// log x, x ≥ the smallest normal double after clamping (see the header).
[[gnu::always_inline]] inline double Log(double x) {
  x = std::max(x, kMinNormal);
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  const std::uint64_t biased_exponent = bits >> 52;  // x > 0: no sign bit
  double m = std::bit_cast<double>((bits & 0x000fffffffffffffu) | 0x3ff0000000000000u);  // [1, 2)
  // biased_exponent as a double, exactly: 2^52 + e has e in its low mantissa bits.
  double e = std::bit_cast<double>(biased_exponent | 0x4330000000000000u) - (kTwo52 + 1023.0);
  const bool high = m > kSqrt2;
  m = high ? 0.5 * m : m;
  e = high ? e + 1.0 : e;
  const double f = m - 1.0;  // exact (Sterbenz)
  const double s = f / (2.0 + f);
  const double z = s * s;
  // 2 atanh s = 2 s + s · Σ_{k≥1} 2 z^k / (2k + 1), to z^10.
  double p = 2.0 / 21.0;
  p = p * z + 2.0 / 19.0;
  p = p * z + 2.0 / 17.0;
  p = p * z + 2.0 / 15.0;
  p = p * z + 2.0 / 13.0;
  p = p * z + 2.0 / 11.0;
  p = p * z + 2.0 / 9.0;
  p = p * z + 2.0 / 7.0;
  p = p * z + 2.0 / 5.0;
  p = p * z + 2.0 / 3.0;
  const double log_m = 2.0 * s + s * (p * z);
  return e * kLn2Hi + (e * kLn2Lo + log_m);
}

// log(1 + y) for y in [0, 1], to an absolute (not relative) error of ~2e-16: the rounding of
// 1 + y is left uncorrected, which is all the sums it goes into need (they add it to a
// log-likelihood of magnitude ≥ log(ε / W) ≈ −7, whose own rounding is 9e-16).
[[gnu::always_inline]] inline double Log1pAbsolute(double y) { return Log(1.0 + y); }

// log(q + (1 − q) ½ erfc u) from the Chebyshev table; log_q for u > 6, 0 below −6.
[[gnu::always_inline]] inline double MissLogOf(double u, const double* table, double log_q) {
  const double clamped = std::min(std::max(u, kMissLo), kMissHi);
  const double pos = (clamped - kMissLo) * (1.0 / kMissWidth);
  const int j = std::min(static_cast<int>(pos), kIntervals - 1);
  const double t = 2.0 * (pos - j) - 1.0;
  double b1 = 0.0, b2 = 0.0;
  for (int m = kDegree; m >= 1; --m) {
    const double b = table[m * kIntervals + j] + 2.0 * t * b1 - b2;
    b2 = b1;
    b1 = b;
  }
  const double v = table[j] + t * b1 - b2;
  return u > kMissHi ? log_q : (u < kMissLo ? 0.0 : v);
}

// Pointers into a Terms (the kernels take plain arrays).
struct TermArrays {
  const double *x, *y, *c, *log_scale, *s2_vp, *k_vp, *var_fixed, *var_pos, *vertical2, *rssi,
      *weight;
  explicit TermArrays(const ScanLikelihoodBatch::Terms& t)
      : x(t.x.data()),
        y(t.y.data()),
        c(t.c.data()),
        log_scale(t.log_scale.data()),
        s2_vp(t.s2_vp.data()),
        k_vp(t.k_vp.data()),
        var_fixed(t.var_fixed.data()),
        var_pos(t.var_pos.data()),
        vertical2(t.vertical2.data()),
        rssi(t.rssi.data()),
        weight(t.weight.data()) {}
};

// Pass 1 of ScanLogLikelihood for one block: μ, σ², a0 = log(1 − ε) − ½ log(2π σ²) of every
// heard term, and the sums of ω/σ² and ω (R − μ)/σ².
APMAP_SCAN_CLONES
void HeardMoments(const TermArrays& t, std::size_t n, const double* __restrict px,
                  const double* __restrict py, double log_inlier, double* __restrict mu,
                  double* __restrict inv_var, double* __restrict a0, double* __restrict sw,
                  double* __restrict swr) {
  for (std::size_t k = 0; k < kB; ++k) sw[k] = swr[k] = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double tx = t.x[i], ty = t.y[i], c = t.c[i], scale = t.log_scale[i];
    const double s2_vp = t.s2_vp[i], k_vp = t.k_vp[i], var_fixed = t.var_fixed[i];
    const double var_pos = t.var_pos[i], vertical2 = t.vertical2[i];
    const double rssi = t.rssi[i], weight = t.weight[i];
    double* __restrict mu_i = mu + i * kB;
    double* __restrict inv_var_i = inv_var + i * kB;
    double* __restrict a0_i = a0 + i * kB;
    for (std::size_t k = 0; k < kB; ++k) {
      const double dx = px[k] - tx, dy = py[k] - ty;
      const double d2 = dx * dx + dy * dy + vertical2;
      const double m = c - scale * Log(d2 + var_pos);
      const double v = var_fixed + s2_vp / (d2 + k_vp);
      const double inv_v = 1.0 / v;
      mu_i[k] = m;
      inv_var_i[k] = inv_v;
      a0_i[k] = log_inlier - 0.5 * (Log(v) + kLog2Pi);
      const double w = weight * inv_v;
      sw[k] += w;
      swr[k] += w * (rssi - m);
    }
  }
}

// Pass 2: the inlier probabilities at the plain offset b0, and the reweighted sums.
APMAP_SCAN_CLONES
void HeardReweight(const TermArrays& t, std::size_t n, const double* __restrict mu,
                   const double* __restrict inv_var, const double* __restrict a0,
                   const double* __restrict b0, double log_outlier, double* __restrict sw,
                   double* __restrict swr) {
  for (std::size_t k = 0; k < kB; ++k) sw[k] = swr[k] = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double rssi = t.rssi[i], weight = t.weight[i];
    const double* __restrict mu_i = mu + i * kB;
    const double* __restrict inv_var_i = inv_var + i * kB;
    const double* __restrict a0_i = a0 + i * kB;
    for (std::size_t k = 0; k < kB; ++k) {
      const double r = rssi - mu_i[k], z = r - b0[k];
      const double excess = log_outlier - (a0_i[k] - 0.5 * z * z * inv_var_i[k]);
      const double e = Exp(std::min(std::max(excess, -kNegligible), kNegligible));
      const double gamma =
          excess < -kNegligible ? 1.0 : (excess > kNegligible ? 0.0 : 1.0 / (1.0 + e));
      const double w = gamma * weight * inv_var_i[k];
      sw[k] += w;
      swr[k] += w * r;
    }
  }
}

// Pass 3: Σ ω log((1 − ε) N(R − μ − b) + ε / W) at the offset b.
APMAP_SCAN_CLONES
void HeardLog(const TermArrays& t, std::size_t n, const double* __restrict mu,
              const double* __restrict inv_var, const double* __restrict a0,
              const double* __restrict offset, double log_outlier, double* __restrict ll) {
  for (std::size_t i = 0; i < n; ++i) {
    const double rssi = t.rssi[i], weight = t.weight[i];
    const double* __restrict mu_i = mu + i * kB;
    const double* __restrict inv_var_i = inv_var + i * kB;
    const double* __restrict a0_i = a0 + i * kB;
    for (std::size_t k = 0; k < kB; ++k) {
      const double z = rssi - mu_i[k] - offset[k];
      const double a = a0_i[k] - 0.5 * z * z * inv_var_i[k];
      const double hi = std::max(a, log_outlier), lo = std::min(a, log_outlier);
      const double gap = lo - hi;  // ≤ 0
      const double sum = hi + Log1pAbsolute(Exp(std::max(gap, -40.0)));
      ll[k] += weight * (gap < -kNegligible ? hi : sum);
    }
  }
}

// The unheard sites: Σ log P(miss | p) with the threshold R_th − b per position.
APMAP_SCAN_CLONES
void UnheardLog(const TermArrays& t, std::size_t n, const double* __restrict px,
                const double* __restrict py, const double* __restrict threshold,
                const double* __restrict table, double log_q, double* __restrict ll) {
  for (std::size_t i = 0; i < n; ++i) {
    const double tx = t.x[i], ty = t.y[i], c = t.c[i], scale = t.log_scale[i];
    const double s2_vp = t.s2_vp[i], k_vp = t.k_vp[i], var_fixed = t.var_fixed[i];
    const double var_pos = t.var_pos[i], vertical2 = t.vertical2[i];
    for (std::size_t k = 0; k < kB; ++k) {
      const double dx = px[k] - tx, dy = py[k] - ty;
      const double d2 = dx * dx + dy * dy + vertical2;
      const double m = c - scale * Log(d2 + var_pos);
      const double v = var_fixed + s2_vp / (d2 + k_vp);
      const double u = (m - threshold[k]) / std::sqrt(2.0 * v);
      ll[k] += MissLogOf(u, table, log_q);
    }
  }
}

}  // namespace

void ScanLikelihoodBatch::Terms::Clear() {
  for (auto* v :
       {&x, &y, &c, &log_scale, &s2_vp, &k_vp, &var_fixed, &var_pos, &vertical2, &rssi, &weight}) {
    v->clear();
  }
}

void ScanLikelihoodBatch::Terms::Reserve(std::size_t n) {
  for (auto* v :
       {&x, &y, &c, &log_scale, &s2_vp, &k_vp, &var_fixed, &var_pos, &vertical2, &rssi, &weight}) {
    v->reserve(n);
  }
}

void ScanLikelihoodBatch::Terms::Add(const RingTerm& t) {
  x.push_back(t.x_m);
  y.push_back(t.y_m);
  c.push_back(t.c_dbm);
  log_scale.push_back(t.half_10n / kLn10);  // 5 n log10(·) = (5 n / ln 10) log(·)
  s2_vp.push_back(t.slope2 * t.var_pos);
  k_vp.push_back(kRayleighLogVarianceInverse * t.var_pos);
  var_fixed.push_back(t.var_fixed);
  var_pos.push_back(t.var_pos);
  vertical2.push_back(t.vertical2);
  rssi.push_back(t.rssi_dbm);
  weight.push_back(t.weight);
}

ScanLikelihoodBatch::ScanLikelihoodBatch(const ScanLikelihoodModel& model)
    : model_(model), log_miss_q_(std::log(model.miss_q)) {
  // Chebyshev interpolation at the kDegree + 1 Chebyshev nodes of each interval: node k at
  // t_k = cos(π (k + ½) / N), coefficient m = (2 − δ_m0) / N Σ_k f(t_k) cos(π m (k + ½) / N).
  const double q = model.miss_q;
  constexpr std::size_t kNodes = std::size_t{kDegree} + 1;
  constexpr auto kCount = static_cast<std::size_t>(kIntervals);
  const auto n = static_cast<double>(kNodes);
  std::array<double, kNodes * kNodes> basis{};  // cos(π m (k + ½) / N) at m · N + k
  for (std::size_t m = 0; m < kNodes; ++m) {
    for (std::size_t k = 0; k < kNodes; ++k) {
      basis[m * kNodes + k] =
          std::cos(M_PI * static_cast<double>(m) * (static_cast<double>(k) + 0.5) / n);
    }
  }
  for (std::size_t j = 0; j < kCount; ++j) {
    const double u0 = kMissLo + static_cast<double>(j) * kMissWidth;
    std::array<double, kNodes> f{};
    for (std::size_t k = 0; k < kNodes; ++k) {
      const double t = basis[kNodes + k];  // m = 1: the nodes
      const double u = u0 + 0.5 * (t + 1.0) * kMissWidth;
      f[k] = std::log(q + (1.0 - q) * 0.5 * std::erfc(u));
    }
    for (std::size_t m = 0; m < kNodes; ++m) {
      double sum = 0.0;
      for (std::size_t k = 0; k < kNodes; ++k) sum += f[k] * basis[m * kNodes + k];
      miss_table_[m * kCount + j] = sum * (m == 0 ? 1.0 : 2.0) / n;
    }
  }
}

double ScanLikelihoodBatch::MissLog(double u) const {
  return MissLogOf(u, miss_table_.data(), log_miss_q_);
}

void ScanLikelihoodBatch::Reserve(std::size_t heard, std::size_t unheard) {
  heard_.Reserve(heard);
  unheard_.Reserve(unheard);
  for (auto* v : {&mu_, &inv_var_, &a0_}) v->reserve(heard * kBlock);
}

void ScanLikelihoodBatch::SetTerms(std::span<const RingTerm> heard,
                                   std::span<const RingTerm> unheard) {
  heard_.Clear();
  unheard_.Clear();
  for (const RingTerm& t : heard) heard_.Add(t);
  for (const RingTerm& t : unheard) unheard_.Add(t);
  for (auto* v : {&mu_, &inv_var_, &a0_}) v->resize(heard.size() * kBlock);
}

void ScanLikelihoodBatch::Evaluate(std::span<const double> x_m, std::span<const double> y_m,
                                   std::span<double> ll_out) {
  const std::size_t count = x_m.size();
  const TermArrays heard(heard_), unheard(unheard_);
  const std::size_t n = heard_.size(), m = unheard_.size();
  const bool shared_offset = model_.offset_var_db2 > 0.0;
  const double prior_precision = shared_offset ? 1.0 / model_.offset_var_db2 : 0.0;
  for (std::size_t start = 0; start < count; start += kB) {
    const std::size_t len = std::min(kB, count - start);
    // The block's positions, the last one repeated to fill it.
    alignas(64) double px[kB], py[kB], sw[kB], swr[kB], b0[kB], offset[kB], threshold[kB], ll[kB];
    for (std::size_t k = 0; k < kB; ++k) {
      const std::size_t from = start + std::min(k, len - 1);
      px[k] = x_m[from];
      py[k] = y_m[from];
      ll[k] = 0.0;
    }
    HeardMoments(heard, n, px, py, model_.log_inlier, mu_.data(), inv_var_.data(), a0_.data(), sw,
                 swr);
    double precision[kB];
    if (shared_offset) {
      for (std::size_t k = 0; k < kB; ++k) b0[k] = swr[k] / (sw[k] + prior_precision);
      HeardReweight(heard, n, mu_.data(), inv_var_.data(), a0_.data(), b0, model_.log_outlier, sw,
                    swr);
      for (std::size_t k = 0; k < kB; ++k) {
        precision[k] = sw[k] + prior_precision;
        offset[k] = swr[k] / precision[k];
      }
    } else {
      for (std::size_t k = 0; k < kB; ++k) offset[k] = 0.0;
    }
    HeardLog(heard, n, mu_.data(), inv_var_.data(), a0_.data(), offset, model_.log_outlier, ll);
    if (shared_offset) {
      for (std::size_t k = 0; k < kB; ++k) {
        ll[k] += -0.5 * offset[k] * offset[k] * prior_precision -
                 0.5 * std::log(precision[k] / prior_precision);
      }
    }
    for (std::size_t k = 0; k < kB; ++k) threshold[k] = model_.threshold_dbm - offset[k];
    UnheardLog(unheard, m, px, py, threshold, miss_table_.data(), log_miss_q_, ll);
    for (std::size_t k = 0; k < len; ++k) ll_out[start + k] = ll[k];
  }
}

}  // namespace apmap::position
