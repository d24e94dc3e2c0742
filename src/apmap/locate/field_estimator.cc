#include "apmap/locate/field_estimator.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include "apmap/locate/joint_model.h"

namespace apmap::locate {
namespace {

// Covariance grids (log-spaced): ℓ from a bin to a large room, σ_f from the quantisation step
// to the dynamic range of one AP, σ_n from quantisation to heavy fast fading.
constexpr double kLengthsM[] = {0.75, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0};
constexpr double kSignalDb[] = {1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0};
constexpr double kNoiseDb[] = {0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0};
// Indoor shadowing decorrelates within a few metres; a longer smoother reshapes the peak.
constexpr double kSmootherMaxLengthM = 3.0;
// AP above the phone: a phone is held at 1–1.5 m, an AP stands on a desk or shelf (0–1 m
// above it) or hangs from a 2.5–3.5 m ceiling (1–2.5 m above it).
constexpr double kHeightsM[] = {0.5, 1.0, 1.5, 2.0, 2.5};

// The marginal likelihood needs a proper prior on n (as p moves away the log-distance column
// becomes collinear with the constant and a flat prior on n would reward that): indoor n lies
// between 1.6 (corridors) and 4 (through walls), so N(2.5, 1²).
constexpr double kNPrior = 2.5, kNPriorStd = 1.0;

struct Data {
  Eigen::MatrixXd pos;  // N × 2
  Eigen::VectorXd y;    // mean RSSI per bin, dBm
  double h2 = 1.0;
  double c_prior = std::numeric_limits<double>::quiet_NaN(), c_prior_std = 5.0;
  Eigen::MatrixXd place;  // distinct reading places (bins), M × 2
  double box_area_m2 = 1.0;
};

// −10·log10 r_i(p) for every bin: the coefficient of n in the model (Eigen's vectorised log:
// this is the inner loop of the position search).
Eigen::VectorXd LogColumn(const Data& d, double px, double py, double h2) {
  const Eigen::ArrayXd r2 =
      (px - d.pos.col(0).array()).square() + (py - d.pos.col(1).array()).square() + h2;
  return (-5.0 / std::log(10.0)) * r2.log().matrix();
}

// The GLS fit of (C, n) with the priors, given whitened quantities (w = D^{-1/2}Qᵀ):
// yy = yᵀK⁻¹y, and the 2 × 2 system A = XᵀK⁻¹X, b = XᵀK⁻¹y.
struct Fit {
  double c = 0.0, n = 0.0, ll = -std::numeric_limits<double>::infinity();
};
Fit SolveGls(double yy, const Eigen::Matrix2d& a, const Eigen::Vector2d& b, const Data& d,
             const FieldSettings& s) {
  Eigen::Matrix2d p = Eigen::Matrix2d::Zero();
  Eigen::Vector2d m(0.0, kNPrior);
  p(1, 1) = 1.0 / (kNPriorStd * kNPriorStd);
  if (std::isfinite(d.c_prior)) {
    p(0, 0) = 1.0 / (d.c_prior_std * d.c_prior_std);
    m(0) = d.c_prior;
  }
  const Eigen::Matrix2d ap = a + p;
  const double det = ap.determinant();
  Fit f;
  if (!(det > 0.0)) return f;
  Eigen::Vector2d beta = ap.ldlt().solve(b + p * m);
  if (beta(1) < s.n_min || beta(1) > s.n_max) {  // convex: clamp n, re-solve C
    beta(1) = std::clamp(beta(1), s.n_min, s.n_max);
    beta(0) = (b(0) + p(0, 0) * m(0) - ap(0, 1) * beta(1)) / ap(0, 0);
  }
  const Eigen::Vector2d dm = beta - m;
  const double quad = yy - 2.0 * beta.dot(b) + beta.dot(a * beta) + dm.dot(p * dm);
  f.c = beta(0);
  f.n = beta(1);
  f.ll = -0.5 * quad - 0.5 * std::log(det);
  return f;
}

// The chosen covariance, as its whitening matrix.
struct Whitened {
  Eigen::MatrixXd w;          // D^{-1/2} Qᵀ, K⁻¹ = wᵀw
  Eigen::VectorXd yw;         // w·y
  Eigen::VectorXd ow;         // w·1
  double half_log_det = 0.0;  // ½ log det K
  double length_m = 0.0, signal_db = 0.0, noise_db = 0.0;
};

// Σ log v for positive v of moderate range (here 0.25 … 10⁵): the log of products of 16, a
// sixteenth of the logarithms (the marginal likelihood needs it 72 times per position).
double SumLog(const Eigen::ArrayXd& v) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < v.size(); i += 16) {
    double prod = 1.0;
    for (Eigen::Index k = i; k < std::min<Eigen::Index>(i + 16, v.size()); ++k) prod *= v(k);
    sum += std::log(prod);
  }
  return sum;
}

// The correlation matrices R_ℓ = exp(−d²/2ℓ²) of the bins, one per grid length, as their
// eigendecompositions R = Q Λ Qᵀ: they do not depend on the AP position, so they are computed
// once per transmitter and every (σ_f, σ_n, p) reuses them (K = σ_f² R + σ_n² I = Q(σ_f²Λ+σ_n²)Qᵀ).
struct Correlation {
  double length_m = 0.0;
  Eigen::ArrayXd lambda;  // eigenvalues, clipped at 0
  Eigen::MatrixXd q;      // eigenvectors (columns)
};

std::vector<Correlation> DecomposeCorrelations(const Data& d) {
  const Eigen::Index n = d.pos.rows();
  Eigen::MatrixXd d2(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) d2(i, j) = (d.pos.row(i) - d.pos.row(j)).squaredNorm();
  }
  std::vector<Correlation> out;
  for (double len : kLengthsM) {
    const Eigen::MatrixXd r = (-d2 / (2.0 * len * len)).array().exp().matrix();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(r);
    if (eig.info() != Eigen::Success) continue;
    out.push_back({len, eig.eigenvalues().cwiseMax(0.0).array(), eig.eigenvectors()});
  }
  return out;
}

// Step 2: (ℓ, σ_f, σ_n) and h by the marginal likelihood at (px, py). h only changes the mean
// model's log-distance column; the chosen h² is returned in `h2`.
Whitened FitCovariance(const Data& d, std::span<const Correlation> correlations,
                       std::span<const double> heights_m, double px, double py,
                       const FieldSettings& s, double& h2) {
  const Eigen::Index n = d.pos.rows();
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n);
  double best = -std::numeric_limits<double>::infinity();
  Whitened out;
  const Correlation* best_r = nullptr;
  Eigen::ArrayXd best_dk;
  for (const double h : heights_m) {
    const double h2_try = std::max(h * h, 1e-6);
    const Eigen::VectorXd l = LogColumn(d, px, py, h2_try);
    for (const Correlation& r : correlations) {
      const Eigen::ArrayXd yt = (r.q.transpose() * d.y).array();
      const Eigen::ArrayXd ot = (r.q.transpose() * ones).array();
      const Eigen::ArrayXd lt = (r.q.transpose() * l).array();
      for (double sf : kSignalDb) {
        for (double sn : kNoiseDb) {
          const Eigen::ArrayXd dk = r.lambda * (sf * sf) + sn * sn;
          const Eigen::ArrayXd inv = dk.inverse();
          Eigen::Matrix2d a;
          a << (ot * ot * inv).sum(), (ot * lt * inv).sum(), (ot * lt * inv).sum(),
              (lt * lt * inv).sum();
          const Eigen::Vector2d b((ot * yt * inv).sum(), (lt * yt * inv).sum());
          const Fit f = SolveGls((yt * yt * inv).sum(), a, b, d, s);
          const double ll = f.ll - 0.5 * SumLog(dk);
          if (ll > best) {
            best = ll;
            out.length_m = r.length_m;
            out.signal_db = sf;
            out.noise_db = sn;
            best_r = &r;
            best_dk = dk;
            h2 = h2_try;
          }
        }
      }
    }
  }
  if (best_r == nullptr) return out;  // every eigendecomposition failed: w stays empty
  out.w = best_dk.rsqrt().matrix().asDiagonal() * best_r->q.transpose();
  out.yw = out.w * d.y;
  out.ow = out.w * ones;
  out.half_log_det = 0.5 * best_dk.log().sum();
  return out;
}

// The peak of the RSSI field smoothed without a path-loss model: a GP with a constant mean,
// (ℓ, σ_f, σ_n) by REML, its posterior mean at the bins
//   ŷ = μ̂ + σ_f² R (σ_f² R + σ_n² I)⁻¹ (y − μ̂) = μ̂ + Q diag(σ_f²λ / (σ_f²λ + σ_n²)) Qᵀ (y − μ̂),
// and the bin where it is largest (a reading place, so the peak cannot leave the survey).
// Model-free, it has no opinion beyond the readings: a vote for the near regime only. It is
// meant to remove single-scan noise and small-scale shadowing, not the AP's own peak, so ℓ is
// at most kSmootherMaxLengthM (a free ℓ of 12 m flattened a beacon's peak 2.7 m off in the
// UJI excerpt test).
std::pair<double, double> SmoothedPeak(const Data& d, std::span<const Correlation> correlations) {
  const Eigen::Index n = d.pos.rows();
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n);
  double best = -std::numeric_limits<double>::infinity();
  Eigen::VectorXd smooth;
  for (const Correlation& r : correlations) {
    if (r.length_m > kSmootherMaxLengthM) continue;
    const Eigen::ArrayXd yt = (r.q.transpose() * d.y).array();
    const Eigen::ArrayXd ot = (r.q.transpose() * ones).array();
    for (double sf : kSignalDb) {
      for (double sn : kNoiseDb) {
        const Eigen::ArrayXd dk = r.lambda * (sf * sf) + sn * sn;
        const Eigen::ArrayXd inv = dk.inverse();
        const double oo = (ot * ot * inv).sum();
        const double mu = (ot * yt * inv).sum() / oo;
        const Eigen::ArrayXd res = yt - mu * ot;
        const double ll = -0.5 * (res * res * inv).sum() - 0.5 * SumLog(dk) - 0.5 * std::log(oo);
        if (ll > best) {
          best = ll;
          const Eigen::ArrayXd gain = r.lambda * (sf * sf) * inv;
          smooth = (mu * ones + r.q * (gain * res).matrix()).eval();
        }
      }
    }
  }
  if (smooth.size() != n) return {d.pos(0, 0), d.pos(0, 1)};
  Eigen::Index k = 0;
  smooth.maxCoeff(&k);
  return {d.pos(k, 0), d.pos(k, 1)};
}

struct Cell {
  double x = 0.0, y = 0.0, ll = 0.0, area = 0.0;
  Fit fit;
  double near_share = 0.0;  // of the place prior (EvaluatePlacePrior)
};

// log p(position): a mixture of "near where the readings were taken" (the reading places
// blurred by a Gaussian of place_prior_m) with weight place_prior_weight, and uniform over the
// search box (an AP far outside the walked area); near_share is the first component's share.
struct PlacePrior {
  double log = 0.0, near_share = 0.0;
};
PlacePrior EvaluatePlacePrior(const Data& d, const FieldSettings& s, double px, double py) {
  if (!(s.place_prior_weight > 0.0)) return {};
  const double inv_2s2 = 1.0 / (2.0 * s.place_prior_m * s.place_prior_m);
  double g = 0.0;
  for (Eigen::Index i = 0; i < d.place.rows(); ++i) {
    const double dx = px - d.place(i, 0), dy = py - d.place(i, 1);
    const double u = (dx * dx + dy * dy) * inv_2s2;
    if (u < 40.0) g += std::exp(-u);  // e^-40 ≈ 4e-18: below the uniform part's share
  }
  g *= inv_2s2 / M_PI / static_cast<double>(d.place.rows());
  const double near = s.place_prior_weight * g;
  const double total = near + (1.0 - s.place_prior_weight) / d.box_area_m2;
  return {std::log(total), near / total};
}

// L at many positions: the log-distance columns are whitened as one matrix product.
void Evaluate(const Data& d, const Whitened& wh, const FieldSettings& s, std::vector<Cell>& cells) {
  constexpr std::size_t kChunk = 256;
  const double yy = wh.yw.squaredNorm();
  const double oo = wh.ow.squaredNorm(), oy = wh.ow.dot(wh.yw);
  Eigen::MatrixXd cols(d.pos.rows(), static_cast<Eigen::Index>(kChunk));
  for (std::size_t start = 0; start < cells.size(); start += kChunk) {
    const std::size_t count = std::min(kChunk, cells.size() - start);
    for (std::size_t k = 0; k < count; ++k) {
      cols.col(static_cast<Eigen::Index>(k)) =
          LogColumn(d, cells[start + k].x, cells[start + k].y, d.h2);
    }
    const Eigen::MatrixXd lw = wh.w * cols.leftCols(static_cast<Eigen::Index>(count));
    for (std::size_t k = 0; k < count; ++k) {
      const auto col = lw.col(static_cast<Eigen::Index>(k));
      Eigen::Matrix2d a;
      a << oo, wh.ow.dot(col), wh.ow.dot(col), col.squaredNorm();
      const Eigen::Vector2d b(oy, col.dot(wh.yw));
      Cell& c = cells[start + k];
      c.fit = SolveGls(yy, a, b, d, s);
      const PlacePrior prior = EvaluatePlacePrior(d, s, c.x, c.y);
      c.ll = c.fit.ll + prior.log;
      c.near_share = prior.near_share;
    }
  }
}

struct SearchBox {
  double x0, y0, x1, y1;
};

// Step 3: a coarse grid, then zoom: the best keep_cells cells are split 4 × 4 and evaluated,
// level by level, until the cells are no larger than res_m. Returns the leaves (every cell
// not split, with its own area): they tile the box, so the posterior mass and the 95 % region
// come from them directly.
std::vector<Cell> SearchPosition(const Data& d, const Whitened& wh, const SearchBox& box,
                                 const FieldSettings& s, double coarse_m) {
  const int nx = std::max(1, static_cast<int>(std::ceil((box.x1 - box.x0) / coarse_m)));
  const int ny = std::max(1, static_cast<int>(std::ceil((box.y1 - box.y0) / coarse_m)));
  std::vector<Cell> level;
  level.reserve(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      level.push_back({box.x0 + (i + 0.5) * coarse_m,
                       box.y0 + (j + 0.5) * coarse_m,
                       0.0,
                       coarse_m * coarse_m,
                       {},
                       0.0});
    }
  }
  Evaluate(d, wh, s, level);
  std::vector<Cell> leaves;
  double size_m = coarse_m;
  while (size_m > s.res_m * (1.0 + 1e-9)) {
    const std::size_t keep = std::min(s.keep_cells, level.size());
    std::partial_sort(level.begin(), level.begin() + static_cast<std::ptrdiff_t>(keep), level.end(),
                      [](const Cell& a, const Cell& b) { return a.ll > b.ll; });
    leaves.insert(leaves.end(), level.begin() + static_cast<std::ptrdiff_t>(keep), level.end());
    const double child_m = size_m / 4.0;
    std::vector<Cell> next;
    next.reserve(keep * 16);
    for (std::size_t k = 0; k < keep; ++k) {
      const Cell& c = level[k];
      for (int b = 0; b < 4; ++b) {
        for (int a = 0; a < 4; ++a) {
          next.push_back({c.x - 0.5 * size_m + (a + 0.5) * child_m,
                          c.y - 0.5 * size_m + (b + 0.5) * child_m,
                          0.0,
                          child_m * child_m,
                          {},
                          0.0});
        }
      }
    }
    Evaluate(d, wh, s, next);
    level = std::move(next);
    size_m = child_m;
  }
  leaves.insert(leaves.end(), level.begin(), level.end());
  return leaves;
}

// Area of the 95 % highest-posterior region of exp(ll) (cells carry their own areas).
double HighestPosteriorArea(std::vector<Cell> cells, double mass = 0.95) {
  double best = -std::numeric_limits<double>::infinity();
  for (const Cell& c : cells) best = std::max(best, c.ll);
  std::sort(cells.begin(), cells.end(), [](const Cell& a, const Cell& b) { return a.ll > b.ll; });
  double total = 0.0;
  for (const Cell& c : cells) total += std::exp(c.ll - best) * c.area;
  double acc = 0.0, area = 0.0;
  for (const Cell& c : cells) {
    acc += std::exp(c.ll - best) * c.area;
    area += c.area;
    if (acc >= mass * total) break;
  }
  return area;
}

std::vector<PosteriorCell> Normalised(const std::vector<Cell>& cells) {
  double best = -std::numeric_limits<double>::infinity();
  for (const Cell& c : cells) best = std::max(best, c.ll);
  std::vector<PosteriorCell> out;
  out.reserve(cells.size());
  double total = 0.0;
  for (const Cell& c : cells) {
    out.push_back({c.x, c.y, std::exp(c.ll - best) * c.area, c.near_share});
    total += out.back().mass;
  }
  for (PosteriorCell& c : out) c.mass /= total;
  return out;
}

}  // namespace

double PosteriorRadius(const FieldEstimate& f, double x_m, double y_m, double mass) {
  // Within the more probable regime of the place prior: near the readings or anywhere.
  const bool near = f.near_probability >= 0.5;
  std::vector<std::pair<double, double>> by_distance;  // (distance, mass)
  by_distance.reserve(f.posterior.size());
  double total = 0.0;
  for (const PosteriorCell& c : f.posterior) {
    const double m = c.mass * (near ? c.near_share : 1.0 - c.near_share);
    by_distance.emplace_back(std::hypot(c.x_m - x_m, c.y_m - y_m), m);
    total += m;
  }
  std::sort(by_distance.begin(), by_distance.end());
  double acc = 0.0;
  for (const auto& [distance, m] : by_distance) {
    acc += m;
    if (acc >= mass * total) return distance;
  }
  return by_distance.empty() ? 0.0 : by_distance.back().first;
}

void FieldSettings::Validate() const {
  if (!(bin_m > 0.0) || max_bins < 3 || !(height_offset_m >= 0.0) || !(n_min > 0.0) ||
      !(n_max > n_min) || !(margin_m >= 0.0) || !(coarse_m > 0.0) || !(res_m > 0.0) ||
      res_m > coarse_m || keep_cells < 1 || max_coarse_cells < 1 || iterations < 1 ||
      min_points < 3 || !(place_prior_m > 0.0) ||
      !(place_prior_weight >= 0.0 && place_prior_weight < 1.0)) {
    throw std::invalid_argument(
        "field: bin_m > 0, max_bins >= 3, height_offset_m >= 0, 0 < n_min < n_max, "
        "margin_m >= 0, 0 < res_m <= coarse_m, keep_cells >= 1, max_coarse_cells >= 1, "
        "iterations >= 1, min_points >= 3, place_prior_m > 0, 0 <= place_prior_weight < 1 "
        "required");
  }
}

FieldEstimate EstimateField(std::span<const Measurement> measurements,
                            const FieldSettings& settings, double c_prior_dbm,
                            double c_prior_std_db) {
  return EstimateField(ToReadings(measurements), settings, c_prior_dbm, c_prior_std_db);
}

FieldEstimate EstimateField(std::span<const Reading> measurements, const FieldSettings& settings,
                            double c_prior_dbm, double c_prior_std_db) {
  settings.Validate();
  FieldEstimate est;
  // Coarser bins rather than the strongest ones: choosing bins by their own RSSI biases the
  // slope flat (issue 8), coarser bins only smooth.
  double bin_m = settings.bin_m;
  std::vector<joint::Bin> bins = joint::BinMeasurements(measurements, bin_m);
  while (bins.size() > settings.max_bins) {
    bin_m *= 1.5;
    bins = joint::BinMeasurements(measurements, bin_m);
  }
  est.bins = static_cast<int>(bins.size());
  if (static_cast<int>(bins.size()) < settings.min_points) return est;
  std::stable_sort(bins.begin(), bins.end(),
                   [](const joint::Bin& a, const joint::Bin& b) { return a.rssi > b.rssi; });
  Data d;
  const Eigen::Index n = static_cast<Eigen::Index>(bins.size());
  d.pos.resize(n, 2);
  d.y.resize(n);
  SearchBox box{bins[0].x, bins[0].y, bins[0].x, bins[0].y};
  for (Eigen::Index i = 0; i < n; ++i) {
    const joint::Bin& b = bins[static_cast<std::size_t>(i)];
    d.pos(i, 0) = b.x;
    d.pos(i, 1) = b.y;
    d.y(i) = b.rssi;
    box = {std::min(box.x0, b.x), std::min(box.y0, b.y), std::max(box.x1, b.x),
           std::max(box.y1, b.y)};
  }
  d.h2 = std::max(settings.height_offset_m * settings.height_offset_m, 1e-6);
  d.c_prior = c_prior_dbm;
  d.c_prior_std = c_prior_std_db;
  box = {box.x0 - settings.margin_m, box.y0 - settings.margin_m, box.x1 + settings.margin_m,
         box.y1 + settings.margin_m};
  d.place = d.pos;
  d.box_area_m2 = std::max((box.x1 - box.x0) * (box.y1 - box.y0), 1.0);
  double coarse_m = settings.coarse_m;
  while (((box.x1 - box.x0) / coarse_m + 1.0) * ((box.y1 - box.y0) / coarse_m + 1.0) >
         static_cast<double>(settings.max_coarse_cells)) {
    coarse_m *= 1.25;
  }
  double px = bins[0].x, py = bins[0].y;
  std::vector<Cell> cells;
  Whitened wh;
  const std::vector<Correlation> correlations = DecomposeCorrelations(d);
  std::tie(est.peak_x_m, est.peak_y_m) = SmoothedPeak(d, correlations);
  std::vector<double> heights{settings.height_offset_m};
  if (settings.fit_height) heights.assign(std::begin(kHeightsM), std::end(kHeightsM));
  for (int it = 0; it < settings.iterations; ++it) {
    wh = FitCovariance(d, correlations, heights, px, py, settings, d.h2);
    if (wh.w.rows() != n) return est;  // no eigendecomposition succeeded
    cells = SearchPosition(d, wh, box, settings, coarse_m);
    const Cell& best = *std::max_element(cells.begin(), cells.end(),
                                         [](const Cell& a, const Cell& b) { return a.ll < b.ll; });
    px = best.x;
    py = best.y;
    est.c_dbm = best.fit.c;
    est.n = best.fit.n;
    est.log_likelihood = best.ll - wh.half_log_det;
  }
  est.ok = true;
  est.x_m = px;
  est.y_m = py;
  est.length_m = wh.length_m;
  est.signal_db = wh.signal_db;
  est.noise_db = wh.noise_db;
  est.height_m = std::sqrt(d.h2);
  est.posterior = Normalised(cells);
  for (const PosteriorCell& c : est.posterior) est.near_probability += c.mass * c.near_share;
  est.area95_m2 = HighestPosteriorArea(std::move(cells));
  est.r95_m = std::sqrt(est.area95_m2 / M_PI);
  return est;
}

}  // namespace apmap::locate
