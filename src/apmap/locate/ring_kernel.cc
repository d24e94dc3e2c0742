#include "apmap/locate/ring_kernel.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

// Function multi-versioning: an AVX2+FMA clone next to the portable one, chosen at load time
// (x86-64 Linux with GCC ≥ 11 or Clang ≥ 14); elsewhere just the portable code. Not in
// sanitizer builds: the clones' resolvers run during relocation, before the sanitizer
// runtime is set up (the ThreadSanitizer build crashed there).
#if defined(__x86_64__) && defined(__linux__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(__SANITIZE_THREAD__) && (defined(__clang__) || (defined(__GNUC__) && __GNUC__ >= 11))
#define APMAP_KERNEL_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define APMAP_KERNEL_CLONES
#endif

namespace apmap::locate {
namespace {

constexpr std::size_t kChunk = 256;  // rings per float partial sum
constexpr int kLanes = 8;

// e^x for x in [−87, 0] (the caller clamps). Cephes expf: x = n·ln2 + r, |r| ≤ ln2/2,
// e^r by a degree-6 polynomial, 2^n by building the float exponent.
[[gnu::always_inline]] inline float ExpNeg(float x) {
  x = std::max(x, -87.0f);
  const float t = x * 1.44269504088896341f;
  const float n = (t + 12582912.0f) - 12582912.0f;  // round to nearest (|t| < 2^22)
  float r = x - n * 0.693359375f;
  r = r - n * -2.12194440e-4f;
  float p = 1.9875691500e-4f;
  p = p * r + 1.3981999507e-3f;
  p = p * r + 8.3334519073e-3f;
  p = p * r + 4.1665795894e-2f;
  p = p * r + 1.6666665459e-1f;
  p = p * r + 5.0000001201e-1f;
  const float e = p * r * r + r + 1.0f;
  const std::int32_t bits = (static_cast<std::int32_t>(n) + 127) * (1 << 23);
  return e * std::bit_cast<float>(bits);
}

// Terms of rings [k0, k0 + len) at point (px, py) into out (len a multiple of kLanes).
APMAP_KERNEL_CLONES
void TermsSum(const float* __restrict rx, const float* __restrict ry, const float* __restrict rd,
              const float* __restrict rc, const float* __restrict rw, std::size_t len, float px,
              float py, float q_cut, float* __restrict out) {
  for (std::size_t k = 0; k < len; ++k) {
    const float dx = px - rx[k];
    const float dy = py - ry[k];
    const float dd = std::sqrt(dx * dx + dy * dy) - rd[k];
    const float q = dd * dd * rc[k];
    // Branch-free truncation (a select would stop GCC from vectorising the loop).
    const float keep = static_cast<float>(q <= q_cut);
    out[k] = keep * rw[k] * ExpNeg(-q);
  }
}

APMAP_KERNEL_CLONES
void TermsLog(const float* __restrict rx, const float* __restrict ry, const float* __restrict rd,
              const float* __restrict rc, const float* __restrict rw, std::size_t len, float px,
              float py, float* __restrict out) {
  for (std::size_t k = 0; k < len; ++k) {
    const float dx = px - rx[k];
    const float dy = py - ry[k];
    const float dd = std::sqrt(dx * dx + dy * dy) - rd[k];
    out[k] = rw[k] - dd * dd * rc[k];
  }
}

// Interval of |Δd| over a disc of radius h around (px, py): [dmin, dmax], as q = Δd²·c.
#define APMAP_BOUND_Q                                       \
  const float dx = px - rx[k];                              \
  const float dy = py - ry[k];                              \
  const float r = std::sqrt(dx * dx + dy * dy);             \
  const float rmin = std::max(r - h, 0.0f);                 \
  const float a = rmin - rd[k];                             \
  const float b = r + h - rd[k];                            \
  const float dmin = a > 0.0f ? a : (b < 0.0f ? -b : 0.0f); \
  const float dmax = std::max(std::fabs(a), std::fabs(b));  \
  const float qmin = dmin * dmin * rc[k];                   \
  const float qmax = dmax * dmax * rc[k];

// Bounds of the thesis-sum terms over the disc.
APMAP_KERNEL_CLONES
void BoundTermsSum(const float* __restrict rx, const float* __restrict ry,
                   const float* __restrict rd, const float* __restrict rc,
                   const float* __restrict rw, std::size_t len, float px, float py, float h,
                   float q_cut, float* __restrict lo, float* __restrict up) {
  for (std::size_t k = 0; k < len; ++k) {
    APMAP_BOUND_Q
    up[k] = static_cast<float>(qmin <= q_cut) * rw[k] * ExpNeg(-qmin);
    lo[k] = static_cast<float>(qmax <= q_cut) * rw[k] * ExpNeg(-qmax);
  }
}

// Bounds of the log-likelihood terms over the disc.
APMAP_KERNEL_CLONES
void BoundTermsLog(const float* __restrict rx, const float* __restrict ry,
                   const float* __restrict rd, const float* __restrict rc,
                   const float* __restrict rw, std::size_t len, float px, float py, float h,
                   float* __restrict lo, float* __restrict up) {
  for (std::size_t k = 0; k < len; ++k) {
    APMAP_BOUND_Q
    up[k] = rw[k] - qmin;
    lo[k] = rw[k] - qmax;
  }
}
#undef APMAP_BOUND_Q

double LaneSum(const float* v, std::size_t len) {
  std::array<float, kLanes> acc{};
  for (std::size_t k = 0; k < len; k += kLanes) {
    for (int l = 0; l < kLanes; ++l)
      acc[static_cast<std::size_t>(l)] += v[k + static_cast<std::size_t>(l)];
  }
  double s = 0.0;
  for (float a : acc) s += static_cast<double>(a);
  return s;
}

double LaneAbsSum(const float* v, std::size_t len) {
  std::array<float, kLanes> acc{};
  for (std::size_t k = 0; k < len; k += kLanes) {
    for (int l = 0; l < kLanes; ++l) {
      acc[static_cast<std::size_t>(l)] += std::fabs(v[k + static_cast<std::size_t>(l)]);
    }
  }
  double s = 0.0;
  for (float a : acc) s += static_cast<double>(a);
  return s;
}

thread_local unsigned long long g_ring_evaluations = 0;

}  // namespace

unsigned long long& RingEvaluationCounter() { return g_ring_evaluations; }

double EvaluateReference(const RingSet& rings, double x_rel_m, double y_rel_m) {
  double total = 0.0;
  for (std::size_t k = 0; k < rings.count; ++k) {
    const double dx = x_rel_m - static_cast<double>(rings.x[k]);
    const double dy = y_rel_m - static_cast<double>(rings.y[k]);
    const double dd = std::sqrt(dx * dx + dy * dy) - static_cast<double>(rings.d[k]);
    const double q = dd * dd * static_cast<double>(rings.c[k]);
    const double w = static_cast<double>(rings.w[k]);
    total += rings.fusion == Fusion::kSum ? w * std::exp(-q) : w - q;
  }
  return total;
}

void EvaluateGridReference(const RingSet& rings, const GridSpec& spec,
                           std::vector<double>& values) {
  values.assign(spec.size(), 0.0);
  EvaluateRowsReference(rings, spec, 0, spec.ny, values);
}

void EvaluateRowsReference(const RingSet& rings, const GridSpec& spec, int j0, int j1,
                           std::vector<double>& values) {
  for (int j = std::max(j0, 0); j < std::min(j1, spec.ny); ++j) {
    for (int i = 0; i < spec.nx; ++i) {
      values[static_cast<std::size_t>(j) * static_cast<std::size_t>(spec.nx) +
             static_cast<std::size_t>(i)] =
          EvaluateReference(rings, spec.X(i) - rings.ref_x_m, spec.Y(j) - rings.ref_y_m);
    }
  }
}

double EvaluateFast(const RingSet& rings, double x_rel_m, double y_rel_m) {
  double value = 0.0;
  EvaluateFastPoints(rings, {&x_rel_m, 1}, {&y_rel_m, 1}, {&value, 1});
  return value;
}

void EvaluateFastPoints(const RingSet& rings, std::span<const double> x_rel_m,
                        std::span<const double> y_rel_m, std::span<double> out) {
  alignas(64) std::array<float, kChunk> terms;
  const std::size_t points = std::min({x_rel_m.size(), y_rel_m.size(), out.size()});
  std::fill(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(points), 0.0);
  const std::size_t n = rings.padded();
  for (std::size_t k0 = 0; k0 < n; k0 += kChunk) {
    const std::size_t len = std::min(kChunk, n - k0);
    for (std::size_t p = 0; p < points; ++p) {
      const float px = static_cast<float>(x_rel_m[p]);
      const float py = static_cast<float>(y_rel_m[p]);
      if (rings.fusion == Fusion::kSum) {
        TermsSum(&rings.x[k0], &rings.y[k0], &rings.d[k0], &rings.c[k0], &rings.w[k0], len, px, py,
                 rings.q_cut, terms.data());
      } else {
        TermsLog(&rings.x[k0], &rings.y[k0], &rings.d[k0], &rings.c[k0], &rings.w[k0], len, px, py,
                 terms.data());
      }
      out[p] += LaneSum(terms.data(), len);
    }
  }
  g_ring_evaluations += n * points;
}

void AccumulateRegionFast(const RingSet& rings, const GridSpec& spec, int i0, int i1, int j0,
                          int j1, std::vector<double>& values) {
  // Row segments of up to kSegment cells share each pass over the rings.
  constexpr int kSegment = 64;
  std::array<double, kSegment> xs, ys, v;
  const double ox = spec.x0_m - rings.ref_x_m;
  const double oy = spec.y0_m - rings.ref_y_m;
  const int ib = std::max(i0, 0), ie = std::min(i1, spec.nx);
  for (int j = std::max(j0, 0); j < std::min(j1, spec.ny); ++j) {
    for (int s0 = ib; s0 < ie; s0 += kSegment) {
      const int len = std::min(kSegment, ie - s0);
      for (int t = 0; t < len; ++t) {
        xs[static_cast<std::size_t>(t)] = ox + spec.res_m * (s0 + t);
        ys[static_cast<std::size_t>(t)] = oy + spec.res_m * j;
      }
      const std::size_t count = static_cast<std::size_t>(len);
      EvaluateFastPoints(rings, {xs.data(), count}, {ys.data(), count}, {v.data(), count});
      for (int t = 0; t < len; ++t) {
        values[static_cast<std::size_t>(j) * static_cast<std::size_t>(spec.nx) +
               static_cast<std::size_t>(s0 + t)] += v[static_cast<std::size_t>(t)];
      }
    }
  }
}

ValueBounds BlockBoundsFast(const RingSet& rings, double cx_rel_m, double cy_rel_m,
                            double half_diagonal_m) {
  alignas(64) std::array<float, kChunk> lo;
  alignas(64) std::array<float, kChunk> up;
  const float px = static_cast<float>(cx_rel_m);
  const float py = static_cast<float>(cy_rel_m);
  // 1 mm more than the geometry needs: keeps every cell's rounded |Δd| strictly inside the
  // interval, so truncation decisions of cells and bounds cannot disagree by rounding.
  const float h = static_cast<float>(half_diagonal_m) + 1e-3f;
  const bool sum = rings.fusion == Fusion::kSum;
  double lower = 0.0, upper = 0.0, magnitude = 0.0;
  const std::size_t n = rings.padded();
  for (std::size_t k0 = 0; k0 < n; k0 += kChunk) {
    const std::size_t len = std::min(kChunk, n - k0);
    if (sum) {
      BoundTermsSum(&rings.x[k0], &rings.y[k0], &rings.d[k0], &rings.c[k0], &rings.w[k0], len, px,
                    py, h, rings.q_cut, lo.data(), up.data());
    } else {
      BoundTermsLog(&rings.x[k0], &rings.y[k0], &rings.d[k0], &rings.c[k0], &rings.w[k0], len, px,
                    py, h, lo.data(), up.data());
    }
    lower += LaneSum(lo.data(), len);
    upper += LaneSum(up.data(), len);
    magnitude += LaneAbsSum(lo.data(), len) + LaneAbsSum(up.data(), len);
  }
  g_ring_evaluations += n;
  // Rounding slack: float terms (exp polynomial ≤ 3e-7 relative, float lane sums of ≤ 32
  // terms) differ from exact by far less than 1e-5 of Σ|terms|; 3e-5 leaves a wide margin.
  const double slack = 3e-5 * magnitude;
  return {lower - slack, upper + slack};
}

}  // namespace apmap::locate
