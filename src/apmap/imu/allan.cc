#include "apmap/imu/allan.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "apmap/imu/chi_squared.h"

namespace apmap::imu {
namespace {

using ConstMap = Eigen::Map<const Eigen::ArrayXd>;

// Phase points processed per block by the overlapping statistics: 32 768 doubles (256 KiB), so
// that x[i…], and x[i+m…] for every m < block, stay in the 2nd-level cache for all τ.
constexpr std::int64_t kBlock = 32768;

double ToDouble(std::int64_t v) { return static_cast<double>(v); }

bool IsOverlapping(AllanStatistic s) {
  return s == AllanStatistic::kOadev || s == AllanStatistic::kOhdev;
}

// Σ over i in [begin, end) of the order-2 or order-3 difference at lag m, squared. Eight
// independent partial sums let the compiler vectorise the reduction; the function is also
// compiled for AVX2 and picked at run time where the CPU has it (GCC/Clang target_clones).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(__clang__)
#define APMAP_IMU_TARGET_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define APMAP_IMU_TARGET_CLONES
#endif

APMAP_IMU_TARGET_CLONES
double SecondDifferenceSumOfSquares(const double* x0, const double* x1, const double* x2,
                                    std::int64_t n) {
  double s[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::int64_t i = 0;
  for (; i + 8 <= n; i += 8) {
    for (int j = 0; j < 8; ++j) {
      const double d = x2[i + j] - 2.0 * x1[i + j] + x0[i + j];
      s[j] += d * d;
    }
  }
  double tail = 0.0;
  for (; i < n; ++i) {
    const double d = x2[i] - 2.0 * x1[i] + x0[i];
    tail += d * d;
  }
  return ((s[0] + s[4]) + (s[1] + s[5])) + ((s[2] + s[6]) + (s[3] + s[7])) + tail;
}

APMAP_IMU_TARGET_CLONES
double ThirdDifferenceSumOfSquares(const double* x0, const double* x1, const double* x2,
                                   const double* x3, std::int64_t n) {
  double s[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::int64_t i = 0;
  for (; i + 8 <= n; i += 8) {
    for (int j = 0; j < 8; ++j) {
      const double d = x3[i + j] - 3.0 * x2[i + j] + 3.0 * x1[i + j] - x0[i + j];
      s[j] += d * d;
    }
  }
  double tail = 0.0;
  for (; i < n; ++i) {
    const double d = x3[i] - 3.0 * x2[i] + 3.0 * x1[i] - x0[i];
    tail += d * d;
  }
  return ((s[0] + s[4]) + (s[1] + s[5])) + ((s[2] + s[6]) + (s[3] + s[7])) + tail;
}

double BlockSumOfSquares(const double* x, std::int64_t begin, std::int64_t end, std::int64_t m,
                         int order) {
  const std::int64_t n = end - begin;
  if (n <= 0) return 0.0;
  const double* p = x + begin;
  if (order == 2) return SecondDifferenceSumOfSquares(p, p + m, p + 2 * m, n);
  return ThirdDifferenceSumOfSquares(p, p + m, p + 2 * m, p + 3 * m, n);
}

// Overlapping sums Σ d_k² for every m, block by block over i (cache friendly; see kBlock).
std::vector<double> OverlappingSums(std::span<const double> x, std::span<const std::int64_t> ms,
                                    int order) {
  const auto n_phase = static_cast<std::int64_t>(x.size());
  std::vector<double> sums(ms.size(), 0.0);
  for (std::int64_t begin = 0; begin < n_phase; begin += kBlock) {
    for (std::size_t k = 0; k < ms.size(); ++k) {
      const std::int64_t last = n_phase - order * ms[k];  // exclusive end of i
      const std::int64_t end = std::min(begin + kBlock, last);
      if (end > begin) sums[k] += BlockSumOfSquares(x.data(), begin, end, ms[k], order);
    }
  }
  return sums;
}

// Non-overlapping statistics visit x_0, x_m, x_2m, …: for large m every load is a cache (and
// TLB) miss. Decimator keeps the phase decimated by the last factor used, so that an octave
// list reads a contiguous array half the size of the previous one at each step.
class Decimator {
 public:
  explicit Decimator(std::span<const double> x) : x_(x), current_(x) {}
  // Σ d_k² at averaging factor m (any order of calls): decimate to factor m, then sum the
  // lag-1 differences of the contiguous decimated array with the vectorised kernels.
  double Sum(std::int64_t m, int order) {
    if (m % factor_ != 0) {
      current_ = x_;
      factor_ = 1;
    }
    const auto stride = static_cast<std::size_t>(m / factor_);
    if (stride > 1) {
      std::vector<double> next;
      next.reserve(current_.size() / stride + 1);
      for (std::size_t i = 0; i < current_.size(); i += stride) next.push_back(current_[i]);
      storage_.swap(next);
      current_ = storage_;
      factor_ = m;
    }
    const auto size = static_cast<std::int64_t>(current_.size());
    const double* c = current_.data();
    if (size <= order) return 0.0;
    return order == 2 ? SecondDifferenceSumOfSquares(c, c + 1, c + 2, size - 2)
                      : ThirdDifferenceSumOfSquares(c, c + 1, c + 2, c + 3, size - 3);
  }

 private:
  std::span<const double> x_;
  std::span<const double> current_;
  std::vector<double> storage_;
  std::int64_t factor_ = 1;
};

// MDEV: Σ_j (Σ_{i=j}^{j+m-1} d2_i)², the inner sum kept as a running window sum in long double
// (so the rounding error does not build up over 10⁷ updates).
double ModifiedSum(std::span<const double> x, std::int64_t m) {
  const auto n_phase = static_cast<std::int64_t>(x.size());
  const std::int64_t terms = n_phase - 3 * m + 1;
  if (terms <= 0) return 0.0;
  auto d2 = [&](std::int64_t i) {
    return x[static_cast<std::size_t>(i + 2 * m)] - 2.0 * x[static_cast<std::size_t>(i + m)] +
           x[static_cast<std::size_t>(i)];
  };
  long double window = 0.0L;
  for (std::int64_t i = 0; i < m; ++i) window += static_cast<long double>(d2(i));
  double sum = static_cast<double>(window * window);
  for (std::int64_t j = 1; j < terms; ++j) {
    window += static_cast<long double>(d2(j + m - 1)) - static_cast<long double>(d2(j - 1));
    const double w = static_cast<double>(window);
    sum += w * w;
  }
  return sum;
}

// TOTDEV: second differences on the phase extended by reflection at both ends.
double TotalSum(std::span<const double> x, std::int64_t m) {
  const auto n = static_cast<std::int64_t>(x.size());
  auto at = [&](std::int64_t i) {
    if (i < 0) return 2.0 * x[0] - x[static_cast<std::size_t>(-i)];
    if (i >= n)
      return 2.0 * x[static_cast<std::size_t>(n - 1)] -
             x[static_cast<std::size_t>(2 * (n - 1) - i)];
    return x[static_cast<std::size_t>(i)];
  };
  double sum = 0.0;
  for (std::int64_t i = 1; i <= n - 2; ++i) {
    const double d = at(i - m) - 2.0 * x[static_cast<std::size_t>(i)] + at(i + m);
    sum += d * d;
  }
  return sum;
}

// NIST SP 1065 Table 5 (Howe, Allan, Barnes): simple EDF approximations for the overlapping
// Allan variance, N phase points, averaging factor m, noise exponent alpha.
double OverlappingAdevEdf(double n, double m, int alpha) {
  switch (alpha) {
    case 2:
      return (n + 1.0) * (n - 2.0 * m) / (2.0 * (n - m));
    case 1:
      return std::exp(
          std::sqrt(std::log((n - 1.0) / (2.0 * m)) * std::log((2.0 * m + 1.0) * (n - 1.0) / 4.0)));
    case 0:
      return (3.0 * (n - 1.0) / (2.0 * m) - 2.0 * (n - 2.0) / n) * 4.0 * m * m /
             (4.0 * m * m + 5.0);
    case -1:
      if (m == 1.0) return 2.0 * (n - 2.0) / (2.3 * n - 4.9);
      return 5.0 * n * n / (4.0 * m * (n + 3.0 * m));
    case -2:
      return (n - 2.0) / m * ((n - 1.0) * (n - 1.0) - 3.0 * m * (n - 1.0) + 4.0 * m * m) /
             ((n - 3.0) * (n - 3.0));
    default:
      return 0.0;
  }
}

int AlphaFromSlope(double slope) {
  const long rounded = std::lround(-2.0 * slope - 1.0);
  return static_cast<int>(std::clamp(rounded, -2L, 2L));
}

void FillConfidence(AllanCurve& curve, const AllanOptions& options, std::int64_t n_phase) {
  const double p_lo = 0.5 * (1.0 - options.confidence);
  const double p_hi = 1.0 - p_lo;
  for (std::size_t k = 0; k < curve.points.size(); ++k) {
    AllanPoint& point = curve.points[k];
    const double rel = 1.0 / std::sqrt(ToDouble(point.terms));
    point.simple_lo = std::max(0.0, point.deviation * (1.0 - rel));
    point.simple_hi = point.deviation * (1.0 + rel);
    if (curve.statistic != AllanStatistic::kOadev) continue;
    int alpha = options.alpha;
    if (alpha == AllanOptions::kAutoAlpha) {
      // Local log-log slope from the neighbours (one-sided at the ends); white rate noise when
      // the curve has a single point.
      double slope = -0.5;
      const std::size_t a = k == 0 ? 0 : k - 1;
      const std::size_t b = std::min(k + 1, curve.points.size() - 1);
      if (b > a && curve.points[a].deviation > 0.0 && curve.points[b].deviation > 0.0) {
        slope = std::log(curve.points[b].deviation / curve.points[a].deviation) /
                std::log(curve.points[b].tau_s / curve.points[a].tau_s);
      }
      alpha = AlphaFromSlope(slope);
    }
    const double edf = OverlappingAdevEdf(ToDouble(n_phase), ToDouble(point.m), alpha);
    if (!(edf > 0.0) || !std::isfinite(edf)) continue;
    point.edf = edf;
    point.edf_lo = point.deviation * std::sqrt(edf / ChiSquaredQuantile(p_hi, edf));
    point.edf_hi = point.deviation * std::sqrt(edf / ChiSquaredQuantile(p_lo, edf));
  }
}

}  // namespace

std::string_view ToString(AllanStatistic statistic) {
  switch (statistic) {
    case AllanStatistic::kAdev:
      return "adev";
    case AllanStatistic::kOadev:
      return "oadev";
    case AllanStatistic::kMdev:
      return "mdev";
    case AllanStatistic::kTdev:
      return "tdev";
    case AllanStatistic::kHdev:
      return "hdev";
    case AllanStatistic::kOhdev:
      return "ohdev";
    case AllanStatistic::kTotdev:
      return "totdev";
  }
  return "?";
}

bool ParseAllanStatistic(std::string_view name, AllanStatistic& statistic) {
  for (AllanStatistic s :
       {AllanStatistic::kAdev, AllanStatistic::kOadev, AllanStatistic::kMdev, AllanStatistic::kTdev,
        AllanStatistic::kHdev, AllanStatistic::kOhdev, AllanStatistic::kTotdev}) {
    if (name == ToString(s)) {
      statistic = s;
      return true;
    }
  }
  return false;
}

std::int64_t TermCount(AllanStatistic statistic, std::int64_t rate_samples, std::int64_t m) {
  const std::int64_t big_m = rate_samples;
  if (m < 1 || big_m < 1) return 0;
  std::int64_t n = 0;
  switch (statistic) {
    case AllanStatistic::kAdev:
      n = big_m / m - 1;
      break;
    case AllanStatistic::kOadev:
      n = big_m - 2 * m + 1;
      break;
    case AllanStatistic::kMdev:
    case AllanStatistic::kTdev:
      n = big_m - 3 * m + 2;
      break;
    case AllanStatistic::kHdev:
      n = big_m / m - 2;
      break;
    case AllanStatistic::kOhdev:
      n = big_m - 3 * m + 1;
      break;
    case AllanStatistic::kTotdev:
      n = (m <= big_m && big_m >= 2) ? big_m - 1 : 0;
      break;
  }
  return std::max<std::int64_t>(n, 0);
}

std::int64_t MaxAveragingFactor(AllanStatistic statistic, std::int64_t rate_samples) {
  switch (statistic) {
    case AllanStatistic::kAdev:
      return rate_samples / 2;
    case AllanStatistic::kOadev:
      return rate_samples / 2;
    case AllanStatistic::kMdev:
    case AllanStatistic::kTdev:
      return (rate_samples + 1) / 3;
    case AllanStatistic::kHdev:
      return rate_samples / 3;
    case AllanStatistic::kOhdev:
      return rate_samples / 3;
    case AllanStatistic::kTotdev:
      return rate_samples >= 2 ? rate_samples : 0;
  }
  return 0;
}

std::vector<std::int64_t> AveragingFactors(TauSpacing spacing, AllanStatistic statistic,
                                           std::int64_t rate_samples, std::size_t max_all_taus) {
  const bool total = statistic == AllanStatistic::kTotdev;
  auto keep = [&](std::int64_t m) {
    return total ? TermCount(statistic, rate_samples, m) >= 1
                 : TermCount(statistic, rate_samples, m) >= 2;
  };
  const std::int64_t max_m = MaxAveragingFactor(statistic, rate_samples);
  std::vector<std::int64_t> ms;
  switch (spacing) {
    case TauSpacing::kOctave:
      for (std::int64_t m = 1; m <= max_m; m *= 2) ms.push_back(m);
      break;
    case TauSpacing::kDecade:
      for (std::int64_t decade = 1; decade <= max_m; decade *= 10) {
        for (std::int64_t f : {1, 2, 4}) {
          if (f * decade <= max_m) ms.push_back(f * decade);
        }
      }
      break;
    case TauSpacing::kAll: {
      const auto count = static_cast<std::size_t>(std::max<std::int64_t>(max_m, 0));
      if (count <= max_all_taus) {
        for (std::int64_t m = 1; m <= max_m; ++m) ms.push_back(m);
      } else {
        const double ratio = std::log(ToDouble(max_m)) / static_cast<double>(max_all_taus - 1);
        for (std::size_t k = 0; k < max_all_taus; ++k) {
          const auto m = std::llround(std::exp(ratio * static_cast<double>(k)));
          if (ms.empty() || m > ms.back()) ms.push_back(m);
        }
      }
      break;
    }
  }
  std::erase_if(ms, [&](std::int64_t m) { return !keep(m); });
  return ms;
}

std::vector<std::int64_t> AveragingFactorsForTaus(std::span<const double> taus_s, double tau0_s) {
  if (!(tau0_s > 0.0) || !std::isfinite(tau0_s)) {
    throw std::invalid_argument("sampling period must be positive");
  }
  std::vector<std::int64_t> ms;
  for (double tau : taus_s) {
    if (!(tau > 0.0) || !std::isfinite(tau)) {
      throw std::invalid_argument("every tau must be a positive number of seconds");
    }
    const double ratio = tau / tau0_s;
    if (ratio > 9e15) throw std::invalid_argument("tau too long");
    const auto m = std::llround(ratio);
    if (m < 1) {
      throw std::invalid_argument("tau " + std::to_string(tau) +
                                  " s is shorter than the sampling period " +
                                  std::to_string(tau0_s) + " s");
    }
    ms.push_back(m);
  }
  std::sort(ms.begin(), ms.end());
  ms.erase(std::unique(ms.begin(), ms.end()), ms.end());
  return ms;
}

std::vector<double> PhaseFromRate(std::span<const double> rate, double tau0_s) {
  std::vector<double> phase(rate.size() + 1, 0.0);
  if (rate.empty()) return phase;
  const ConstMap y(rate.data(), static_cast<Eigen::Index>(rate.size()));
  // Any error in the mean only adds a linear ramp to x, which every statistic here cancels
  // exactly; removing it just keeps |x| small. A non-finite sum is left to the caller's check.
  double mean = y.sum() / static_cast<double>(rate.size());
  if (!std::isfinite(mean)) mean = 0.0;
  // Plain double prefix sum: a rounding error made at step k is shared by every later x, so it
  // cancels in every difference x_{i+m} − x_i; only the local rounding of x (~1e-16·|x|) remains.
  double x = 0.0;
  for (std::size_t k = 0; k < rate.size(); ++k) {
    x += (rate[k] - mean) * tau0_s;
    phase[k + 1] = x;
  }
  return phase;
}

namespace {

AllanCurve ComputeDeviationUnchecked(std::span<const double> phase, double tau0_s,
                                     std::span<const std::int64_t> m_list,
                                     const AllanOptions& options);

bool AllFinite(std::span<const double> v) {
  return ConstMap(v.data(), static_cast<Eigen::Index>(v.size())).allFinite();
}

}  // namespace

AllanCurve ComputeDeviation(std::span<const double> phase, double tau0_s,
                            std::span<const std::int64_t> m_list, const AllanOptions& options) {
  if (!AllFinite(phase)) throw std::invalid_argument("phase data contains NaN or infinity");
  return ComputeDeviationUnchecked(phase, tau0_s, m_list, options);
}

namespace {

AllanCurve ComputeDeviationUnchecked(std::span<const double> phase, double tau0_s,
                                     std::span<const std::int64_t> m_list,
                                     const AllanOptions& options) {
  if (!(tau0_s > 0.0) || !std::isfinite(tau0_s)) {
    throw std::invalid_argument("sampling period must be positive");
  }
  if (phase.size() < 3) throw std::invalid_argument("need at least 3 phase points (2 samples)");
  if (!(options.confidence > 0.0 && options.confidence < 1.0)) {
    throw std::invalid_argument("confidence must be in (0, 1)");
  }
  const auto n_phase = static_cast<std::int64_t>(phase.size());
  AllanCurve curve;
  curve.statistic = options.statistic;
  curve.tau0_s = tau0_s;
  curve.rate_samples = n_phase - 1;
  for (std::int64_t m : m_list) {
    if (TermCount(options.statistic, curve.rate_samples, m) < 1) {
      throw std::invalid_argument(
          "log too short for tau = " + std::to_string(ToDouble(m) * tau0_s) + " s (" +
          std::string(ToString(options.statistic)) + " needs more than " +
          std::to_string(curve.rate_samples) + " samples for m = " + std::to_string(m) + ")");
    }
  }
  std::vector<double> overlapping;
  if (IsOverlapping(options.statistic)) {
    overlapping =
        OverlappingSums(phase, m_list, options.statistic == AllanStatistic::kOadev ? 2 : 3);
  }
  Decimator decimator(phase);
  for (std::size_t k = 0; k < m_list.size(); ++k) {
    const std::int64_t m = m_list[k];
    AllanPoint point;
    point.m = m;
    point.tau_s = ToDouble(m) * tau0_s;
    point.terms = TermCount(options.statistic, curve.rate_samples, m);
    const double tau2 = point.tau_s * point.tau_s;
    const double n = ToDouble(point.terms);
    double variance = 0.0;
    switch (options.statistic) {
      case AllanStatistic::kAdev:
        variance = decimator.Sum(m, 2) / (2.0 * tau2 * n);
        break;
      case AllanStatistic::kOadev:
        variance = overlapping[k] / (2.0 * tau2 * n);
        break;
      case AllanStatistic::kMdev:
      case AllanStatistic::kTdev:
        variance = ModifiedSum(phase, m) / (2.0 * ToDouble(m) * ToDouble(m) * tau2 * n);
        break;
      case AllanStatistic::kHdev:
        variance = decimator.Sum(m, 3) / (6.0 * tau2 * n);
        break;
      case AllanStatistic::kOhdev:
        variance = overlapping[k] / (6.0 * tau2 * n);
        break;
      case AllanStatistic::kTotdev:
        variance = TotalSum(phase, m) / (2.0 * tau2 * n);
        break;
    }
    point.deviation = std::sqrt(std::max(variance, 0.0));
    if (options.statistic == AllanStatistic::kTdev) {
      point.deviation *= point.tau_s / std::sqrt(3.0);
    }
    curve.points.push_back(point);
  }
  FillConfidence(curve, options, n_phase);
  return curve;
}

}  // namespace

AllanCurve ComputeDeviationOfRate(std::span<const double> rate, double tau0_s,
                                  std::span<const std::int64_t> m_list,
                                  const AllanOptions& options) {
  if (!(tau0_s > 0.0) || !std::isfinite(tau0_s)) {
    throw std::invalid_argument("sampling period must be positive");
  }
  const std::vector<double> phase = PhaseFromRate(rate, tau0_s);
  // A NaN or infinity in the rate data propagates to the end of the running sum.
  if (!std::isfinite(phase.back())) {
    throw std::invalid_argument("rate data contains NaN or infinity (or overflows)");
  }
  return ComputeDeviationUnchecked(phase, tau0_s, m_list, options);
}

AllanCurve ComputeDeviationOfRateInPlace(std::vector<double>&& rate, double tau0_s,
                                         std::span<const std::int64_t> m_list,
                                         const AllanOptions& options) {
  if (!(tau0_s > 0.0) || !std::isfinite(tau0_s)) {
    throw std::invalid_argument("sampling period must be positive");
  }
  std::vector<double> buffer = std::move(rate);
  if (buffer.empty()) throw std::invalid_argument("need at least 3 phase points (2 samples)");
  const ConstMap y(buffer.data(), static_cast<Eigen::Index>(buffer.size()));
  double mean = y.sum() / static_cast<double>(buffer.size());
  if (!std::isfinite(mean)) mean = 0.0;
  // x_k overwrites y_k once y_k has been added to the running sum (same order of operations
  // as PhaseFromRate, so the results are bit-identical).
  double x = 0.0;
  for (double& v : buffer) {
    const double next = x + (v - mean) * tau0_s;
    v = x;
    x = next;
  }
  buffer.push_back(x);
  if (!std::isfinite(x)) {
    throw std::invalid_argument("rate data contains NaN or infinity (or overflows)");
  }
  return ComputeDeviationUnchecked(buffer, tau0_s, m_list, options);
}

}  // namespace apmap::imu
