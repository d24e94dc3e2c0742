#include "apmap/locate/joint_estimator.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include "apmap/locate/grid_estimator.h"

namespace apmap::locate {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr std::size_t kDenseProfileCells = 4096;     // smaller profile grids are evaluated densely
constexpr double kChi2TwoDof95 = 5.991464547107979;  // −2 ln 0.05: 95 % of a 2-D Gaussian

struct Bin {
  double x = 0.0, y = 0.0, rssi = 0.0;
  int count = 0;
};

std::vector<Bin> BinMeasurements(std::span<const Measurement> measurements, double bin_m) {
  std::map<std::pair<long long, long long>, Bin> bins;
  for (const Measurement& m : measurements) {
    const auto key = std::make_pair(static_cast<long long>(std::floor(m.x_m / bin_m)),
                                    static_cast<long long>(std::floor(m.y_m / bin_m)));
    Bin& b = bins[key];
    b.x += m.x_m;
    b.y += m.y_m;
    b.rssi += m.rssi_dbm;
    ++b.count;
  }
  std::vector<Bin> out;
  out.reserve(bins.size());
  for (auto& [key, b] : bins) {
    b.x /= b.count;
    b.y /= b.count;
    b.rssi /= b.count;
    out.push_back(b);
  }
  return out;
}

struct FitAtPoint {
  double c = 0.0, n = 0.0;
  double ssr = 0.0;   // Σ residual², dB²
  double cost = 0.0;  // ssr + the prior's penalty
};

// Gaussian priors on n and C as penalties in dB²: w_n·(n − n0)² + w_c·(C − c0)² (w = 0: none).
struct Priors {
  double w_n = 0.0, n0 = 0.0, w_c = 0.0, c0 = 0.0;
  double Penalty(double c, double n) const {
    return w_n * (n - n0) * (n - n0) + w_c * (c - c0) * (c - c0);
  }
};

// Constrained, penalised least squares of R = C − 10 n l given the sums over the bins. In
// β = −10 n the normal equations are
//   (Σw + w_c)·C + Σl·β = ΣR + w_c·c0,   Σl·C + (Σl² + w_n/100)·β = ΣRl + (w_n/100)·β0;
// the box on (n, C) is handled by clamping n, re-solving C, clamping C, re-solving n (convex).
FitAtPoint FitSums(double sw, double sl, double sll, double sr, double srl, double srr,
                   const JointSettings& s, const Priors& pr) {
  const auto ssr_of = [&](double c, double n) {
    const double beta = -10.0 * n;
    const double ssr = srr - 2.0 * c * sr - 2.0 * beta * srl + c * c * sw + 2.0 * c * beta * sl +
                       beta * beta * sll;
    return std::max(ssr, 0.0);
  };
  const double wb = pr.w_n / 100.0, beta0 = -10.0 * pr.n0;
  const double a11 = sw + pr.w_c, a12 = sl, a22 = sll + wb;
  const double b1 = sr + pr.w_c * pr.c0, b2 = srl + wb * beta0;
  const double det = a11 * a22 - a12 * a12;
  double n = det > 1e-12 * std::max(a11 * a22, 1e-300) ? -((a11 * b2 - a12 * b1) / det) / 10.0
             : pr.w_n > 0.0                            ? pr.n0
                                                       : 0.5 * (s.n_min + s.n_max);
  n = std::clamp(n, s.n_min, s.n_max);
  double c = (b1 + 10.0 * n * sl) / a11;
  if (c < s.c_min_dbm || c > s.c_max_dbm) {
    c = std::clamp(c, s.c_min_dbm, s.c_max_dbm);
    n = a22 > 1e-12 ? -((b2 - sl * c) / a22) / 10.0 : n;
    n = std::clamp(n, s.n_min, s.n_max);
  }
  const double ssr = ssr_of(c, n);
  return {c, n, ssr, ssr + pr.Penalty(c, n)};
}

struct RssiResidual {
  RssiResidual(double x, double y, double rssi, double h, double scale)
      : x_(x), y_(y), rssi_(rssi), h2_(h * h), inv_scale_(1.0 / scale) {}
  template <typename T>
  bool operator()(const T* p, const T* c, const T* n, T* residual) const {
    const T dx = p[0] - x_, dy = p[1] - y_;
    const T r2 = dx * dx + dy * dy + h2_;
    // log10(sqrt(r2)) = 0.5·log10(r2); r2 ≥ h² > 0 or ≥ 1e-6 (see below).
    residual[0] = (T(rssi_) - (c[0] - T(5.0) * n[0] * log10(r2))) * inv_scale_;
    return true;
  }
  double x_, y_, rssi_, h2_, inv_scale_;
};

// A prior on one parameter as one more residual, in the same units as RssiResidual.
struct PriorResidual {
  double mean, sqrt_w;
  template <typename T>
  bool operator()(const T* v, T* residual) const {
    residual[0] = (v[0] - T(mean)) * sqrt_w;
    return true;
  }
};

// Robust refinement of (x, y, C, n) from a start, boxed to the grid and the bounds of n and C.
// jtj: the Gauss–Newton information of the residuals without the loss (4×4, empty when the
// solve failed).
struct Refined {
  bool usable = false;
  double x = 0.0, y = 0.0, c = 0.0, n = 0.0;
  Eigen::MatrixXd jtj;
};

Refined RefineFit(std::span<const Bin> bins, double x0, double y0, double c0, double n0,
                  const JointSettings& s, const Priors& priors, const GridSpec& spec, double h,
                  bool want_information) {
  Refined out;
  double p[2] = {x0, y0};
  double c = std::clamp(c0, s.c_min_dbm + 1e-6, s.c_max_dbm - 1e-6);
  double n = std::clamp(n0, s.n_min + 1e-6, s.n_max - 1e-6);
  ceres::Problem problem;
  for (const Bin& b : bins) {
    auto* cost = new ceres::AutoDiffCostFunction<RssiResidual, 1, 2, 1, 1>(
        new RssiResidual(b.x, b.y, b.rssi, h, s.robust_scale_db));
    ceres::LossFunction* loss = s.loss == RobustLoss::kCauchy
                                    ? static_cast<ceres::LossFunction*>(new ceres::CauchyLoss(1.0))
                                    : new ceres::HuberLoss(1.0);
    problem.AddResidualBlock(cost, loss, p, &c, &n);
  }
  if (priors.w_n > 0.0) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorResidual, 1, 1>(new PriorResidual{
                                 priors.n0, std::sqrt(priors.w_n) / s.robust_scale_db}),
                             nullptr, &n);
  }
  if (priors.w_c > 0.0) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorResidual, 1, 1>(new PriorResidual{
                                 priors.c0, std::sqrt(priors.w_c) / s.robust_scale_db}),
                             nullptr, &c);
  }
  problem.SetParameterLowerBound(&n, 0, s.n_min);
  problem.SetParameterUpperBound(&n, 0, s.n_max);
  problem.SetParameterLowerBound(&c, 0, s.c_min_dbm);
  problem.SetParameterUpperBound(&c, 0, s.c_max_dbm);
  problem.SetParameterLowerBound(p, 0, spec.X(0));
  problem.SetParameterUpperBound(p, 0, spec.X(spec.nx - 1));
  problem.SetParameterLowerBound(p, 1, spec.Y(0));
  problem.SetParameterUpperBound(p, 1, spec.Y(spec.ny - 1));
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 50;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary solver_summary;
  ceres::Solve(options, &problem, &solver_summary);
  if (!solver_summary.IsSolutionUsable()) return out;
  out.usable = true;
  out.x = p[0];
  out.y = p[1];
  out.c = c;
  out.n = n;
  if (!want_information) return out;
  // Information from the Jacobian of the (unweighted-by-loss) residuals at the solution.
  ceres::Problem::EvaluateOptions eval;
  eval.apply_loss_function = false;
  ceres::CRSMatrix jac;
  double cost = 0.0;
  problem.Evaluate(eval, &cost, nullptr, nullptr, &jac);
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(jac.num_rows, jac.num_cols);
  for (int r = 0; r < jac.num_rows; ++r) {
    for (int k = jac.rows[static_cast<std::size_t>(r)];
         k < jac.rows[static_cast<std::size_t>(r) + 1]; ++k) {
      j(r, jac.cols[static_cast<std::size_t>(k)]) = jac.values[static_cast<std::size_t>(k)];
    }
  }
  out.jtj = j.transpose() * j;
  return out;
}

}  // namespace

void JointSettings::Validate() const {
  if (!(height_offset_m >= 0.0) || !(bin_m > 0.0) || !(res_m > 0.0) || !(margin_m >= 0.0)) {
    throw std::invalid_argument("joint: h >= 0, bin > 0, res > 0, margin >= 0 required");
  }
  if (!(n_min > 0.0 && n_min < n_max) || !(c_min_dbm < c_max_dbm)) {
    throw std::invalid_argument("joint: need 0 < n_min < n_max and c_min < c_max");
  }
  if (!(coarse_window > 0.0)) throw std::invalid_argument("joint: coarse_window > 0 required");
  if (!(n_prior_std > 0.0) || !(c_prior_std_db > 0.0) || !(prior_noise_db > 0.0)) {
    throw std::invalid_argument("joint: prior standard deviations and prior_noise_db > 0 required");
  }
  if (!(robust_scale_db > 0.0) || min_points < 4 || !(max_position_std_m > 0.0) || max_bins < 8 ||
      max_cells < 100) {
    throw std::invalid_argument("joint: robust scale > 0, min_points >= 4, max std > 0");
  }
}

JointEstimate EstimateJoint(std::span<const Measurement> measurements, const JointSettings& s,
                            bool keep_grid) {
  JointEstimate est;
  if (measurements.empty()) {
    est.reason = "no measurements";
    return est;
  }
  double bin_m = s.bin_m;
  std::vector<Bin> bins = BinMeasurements(measurements, bin_m);
  while (bins.size() > s.max_bins) {
    bin_m *= 2.0;
    bins = BinMeasurements(measurements, bin_m);
  }
  if (s.near_window_db > 0.0) {
    double strongest = -1e300;
    for (const Bin& b : bins) strongest = std::max(strongest, b.rssi);
    std::erase_if(bins, [&](const Bin& b) { return b.rssi < strongest - s.near_window_db; });
  }
  est.points = static_cast<int>(bins.size());
  const double h2 = std::max(s.height_offset_m * s.height_offset_m, 1e-6);

  // --- 2. profile grid ---------------------------------------------------------------------
  const Box box = BoundingBox(measurements);
  const double wx = box.max_x_m - box.min_x_m + 2.0 * s.margin_m;
  const double wy = box.max_y_m - box.min_y_m + 2.0 * s.margin_m;
  const double res =
      std::max(s.res_m, std::sqrt(wx * wy / static_cast<double>(s.max_cells)) * 1.01);
  const GridSpec spec = MakeGridSpec(box, s.margin_m, res, s.max_cells * 2);
  if (spec.empty()) {
    est.reason = "profile grid too large";
    return est;
  }
  double sr = 0.0, srr = 0.0;
  for (const Bin& b : bins) {
    sr += b.rssi;
    srr += b.rssi * b.rssi;
  }
  const double sw = static_cast<double>(bins.size());
  // Priors n ~ N(n_prior, n_prior_std²), C ~ N(c_prior, c_prior_std²) as penalties in dB²:
  // SSR/s² + (n − n0)²/σn² + (C − c0)²/σc², times s² with s the nominal shadowing.
  Priors priors;
  if (std::isfinite(s.n_prior)) {
    priors.w_n = (s.prior_noise_db / s.n_prior_std) * (s.prior_noise_db / s.n_prior_std);
    priors.n0 = s.n_prior;
  }
  if (std::isfinite(s.c_prior_dbm)) {
    priors.w_c = (s.prior_noise_db / s.c_prior_std_db) * (s.prior_noise_db / s.c_prior_std_db);
    priors.c0 = s.c_prior_dbm;
  }
  Grid grid;
  grid.spec = spec;
  grid.values.resize(spec.size());
  const auto fit_cell = [&](int i, int j) {
    const double px = spec.X(i), py = spec.Y(j);
    double sl = 0.0, sll = 0.0, srl = 0.0;
    for (const Bin& b : bins) {
      const double l = 0.5 * std::log10((px - b.x) * (px - b.x) + (py - b.y) * (py - b.y) + h2);
      sl += l;
      sll += l * l;
      srl += b.rssi * l;
    }
    return FitSums(sw, sl, sll, sr, srl, srr, s, priors);
  };
  const int dof = std::max(est.points - 4, 1);
  std::vector<FitAtPoint> fits(spec.size());
  const auto index = [&](int i, int j) {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(spec.nx) +
           static_cast<std::size_t>(i);
  };
  std::size_t best = 0;
  const int f = s.coarse_factor;
  if (f <= 1 || spec.size() <= kDenseProfileCells) {
    for (int j = 0; j < spec.ny; ++j) {
      for (int i = 0; i < spec.nx; ++i) {
        const std::size_t k = index(i, j);
        fits[k] = fit_cell(i, j);
        if (fits[k].cost < fits[best].cost) best = k;
      }
    }
  } else {
    // Coarse-to-fine: one cell per f×f block first (its centre cell); blocks whose coarse
    // log-likelihood is within coarse_window of the coarse best, and their 8 neighbours, are
    // then evaluated cell by cell. Every other cell keeps its block's value, so it weighs
    // < e^−coarse_window of the maximum in A and the 95 % region (the profile L is smooth on
    // the scale of h and of the bin spacing, ≥ f·res here).
    const int bx = (spec.nx + f - 1) / f, by = (spec.ny + f - 1) / f;
    std::vector<FitAtPoint> coarse(static_cast<std::size_t>(bx) * static_cast<std::size_t>(by));
    std::size_t coarse_best = 0;
    for (int cj = 0; cj < by; ++cj) {
      for (int ci = 0; ci < bx; ++ci) {
        const std::size_t k = static_cast<std::size_t>(cj) * static_cast<std::size_t>(bx) +
                              static_cast<std::size_t>(ci);
        coarse[k] =
            fit_cell(std::min(ci * f + f / 2, spec.nx - 1), std::min(cj * f + f / 2, spec.ny - 1));
        if (coarse[k].cost < coarse[coarse_best].cost) coarse_best = k;
      }
    }
    const double s2_coarse = std::max(coarse[coarse_best].ssr / dof, 0.25);
    const double limit = coarse[coarse_best].cost + 2.0 * s2_coarse * s.coarse_window;
    std::vector<char> refine(coarse.size(), 0);
    for (int cj = 0; cj < by; ++cj) {
      for (int ci = 0; ci < bx; ++ci) {
        if (coarse[static_cast<std::size_t>(cj) * static_cast<std::size_t>(bx) +
                   static_cast<std::size_t>(ci)]
                .cost > limit) {
          continue;
        }
        for (int dj = std::max(cj - 1, 0); dj <= std::min(cj + 1, by - 1); ++dj) {
          for (int di = std::max(ci - 1, 0); di <= std::min(ci + 1, bx - 1); ++di) {
            refine[static_cast<std::size_t>(dj) * static_cast<std::size_t>(bx) +
                   static_cast<std::size_t>(di)] = 1;
          }
        }
      }
    }
    bool have_best = false;
    for (int j = 0; j < spec.ny; ++j) {
      for (int i = 0; i < spec.nx; ++i) {
        const std::size_t c = static_cast<std::size_t>(j / f) * static_cast<std::size_t>(bx) +
                              static_cast<std::size_t>(i / f);
        const std::size_t k = index(i, j);
        if (!refine[c]) {
          fits[k] = coarse[c];
          continue;
        }
        fits[k] = fit_cell(i, j);
        if (!have_best || fits[k].cost < fits[best].cost) {
          best = k;
          have_best = true;
        }
      }
    }
  }
  const double s2 = std::max(fits[best].ssr / dof, 0.25);  // ≥ (0.5 dB)²: 1 dB quantisation
  for (std::size_t k = 0; k < fits.size(); ++k) grid.values[k] = -fits[k].cost / (2.0 * s2);
  GridEstimate summary = SummariseGrid(std::move(grid), Fusion::kLogLikelihood, 0.75, 0.95);
  est.ok = summary.ok;
  est.grid_x_m = est.x_m = summary.x_m;
  est.grid_y_m = est.y_m = summary.y_m;
  est.c_dbm = fits[best].c;
  est.n = fits[best].n;
  est.residual_std_db = std::sqrt(fits[best].ssr / dof);
  est.grid_at_bound = est.n <= s.n_min + 1e-3 || est.n >= s.n_max - 1e-3 ||
                      est.c_dbm <= s.c_min_dbm + 1e-3 || est.c_dbm >= s.c_max_dbm - 1e-3;
  est.a_m2 = summary.a_m2;
  est.area95_m2 = summary.area95_m2;
  est.r95_m = summary.r95_m;
  if (keep_grid) est.grid = std::move(summary.grid);
  if (!est.ok) {
    est.reason = "profile grid failed";
    return est;
  }
  if (est.points < s.min_points) {
    est.reason = "too few distinct positions";
    return est;
  }
  if (!s.refine) {
    est.reason = "not refined";
    return est;
  }

  // --- 3. robust refinement ------------------------------------------------------------------
  const Refined fit = RefineFit(bins, est.x_m, est.y_m, est.c_dbm, est.n, s, priors, spec,
                                std::sqrt(h2), /*want_information=*/true);
  if (!fit.usable) {
    est.reason = "refinement failed";
    return est;
  }
  const double c = fit.c, n = fit.n;
  est.x_m = fit.x;
  est.y_m = fit.y;
  est.c_dbm = c;
  est.n = n;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(fit.jtj);
  if (fit.jtj.cols() != 4 || lu.rank() < 4 || lu.rcond() < 1e-12) {
    est.reason = "singular normal equations";
    return est;
  }
  // Residuals are in units of robust_scale_db: covariance = (JᵀJ)⁻¹ · (s/scale)².
  const double scaled_s2 = s2 / (s.robust_scale_db * s.robust_scale_db);
  const Eigen::Matrix2d cov = lu.inverse().topLeftCorner(2, 2) * scaled_s2;
  est.position_std_m = std::sqrt(std::max(cov.eigenvalues().real().maxCoeff(), 0.0));
  const bool n_at_bound = n <= s.n_min + 1e-3 || n >= s.n_max - 1e-3;
  const bool c_at_bound = c <= s.c_min_dbm + 1e-3 || c >= s.c_max_dbm - 1e-3;
  if (n_at_bound || c_at_bound) {
    est.reason = n_at_bound ? "n at its bound" : "C at its bound";
  } else if (!(est.position_std_m <= s.max_position_std_m)) {
    est.reason = "position poorly determined";
  } else {
    est.ill_conditioned = false;
    est.reason.clear();
  }
  if (s.model_error) {
    // --- 4b. model discrepancy ---------------------------------------------------------------
    // Indoor misfit is spatially structured (a shelf, a wall), so it does not average out over
    // the bins: treat one residual standard deviation at the nearest bin as a systematic error
    // and map it to metres through the model's slope there, |dR/dr| = 10 n / (r ln 10).
    double d2_min = 1e300;
    for (const Bin& b : bins) {
      d2_min = std::min(d2_min, (b.x - fit.x) * (b.x - fit.x) + (b.y - fit.y) * (b.y - fit.y));
    }
    const double r_near = std::sqrt(d2_min + h2);
    const double sigma_model = est.residual_std_db * r_near * std::log(10.0) / (10.0 * n);
    const Eigen::Matrix2d total = cov + Eigen::Matrix2d::Identity() * sigma_model * sigma_model;
    const double area = kPi * kChi2TwoDof95 * std::sqrt(std::max(total.determinant(), 0.0));
    est.model_error_m = sigma_model;
    if (area > est.area95_m2) {
      est.area95_m2 = area;
      est.r95_m = std::sqrt(area / kPi);
    }
  }
  if (s.jackknife_sectors > 0) {
    // --- 5. sector jackknife ---------------------------------------------------------------
    constexpr double kTwoPi = 6.283185307179586;
    std::vector<Eigen::Vector2d> leave_outs;
    std::vector<Bin> subset;
    for (int k = 0; k < s.jackknife_sectors; ++k) {
      subset.clear();
      for (const Bin& b : bins) {
        const double bearing = std::atan2(b.y - fit.y, b.x - fit.x) + kTwoPi / 2.0;  // [0, 2π]
        const int sector = std::min(static_cast<int>(bearing / kTwoPi * s.jackknife_sectors),
                                    s.jackknife_sectors - 1);
        if (sector != k) subset.push_back(b);
      }
      if (subset.size() == bins.size() || static_cast<int>(subset.size()) < s.min_points) continue;
      const Refined r =
          RefineFit(subset, fit.x, fit.y, c, n, s, priors, spec, std::sqrt(h2), false);
      if (r.usable) leave_outs.emplace_back(r.x, r.y);
    }
    if (leave_outs.size() >= 3) {
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (const auto& q : leave_outs) mean += q;
      mean /= static_cast<double>(leave_outs.size());
      Eigen::Matrix2d cov_j = Eigen::Matrix2d::Zero();
      for (const auto& q : leave_outs) cov_j += (q - mean) * (q - mean).transpose();
      const double m = static_cast<double>(leave_outs.size());
      cov_j *= (m - 1.0) / m;
      const double area = kPi * kChi2TwoDof95 * std::sqrt(std::max(cov_j.determinant(), 0.0));
      est.jackknife_area95_m2 = area;
      if (area > est.area95_m2) {
        est.area95_m2 = area;
        est.r95_m = std::sqrt(area / kPi);
      }
    }
  }
  return est;
}

}  // namespace apmap::locate
