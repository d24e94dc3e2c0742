#include "apmap/locate/joint_model.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "apmap/locate/joint_estimator.h"

namespace apmap::locate::joint {
namespace {

struct RssiResidual {
  RssiResidual(double x, double y, double rssi, double h, double scale)
      : x_(x), y_(y), rssi_(rssi), h2_(h * h), inv_scale_(1.0 / scale) {}
  template <typename T>
  bool operator()(const T* p, const T* c, const T* n, T* residual) const {
    const T dx = p[0] - x_, dy = p[1] - y_;
    const T r2 = dx * dx + dy * dy + h2_;
    // log10(sqrt(r2)) = 0.5·log10(r2); r2 ≥ h² > 0 or ≥ 1e-6 (the caller's floor on h).
    residual[0] =
        (static_cast<T>(rssi_) - (c[0] - static_cast<T>(5.0) * n[0] * log10(r2))) * inv_scale_;
    return true;
  }
  double x_, y_, rssi_, h2_, inv_scale_;
};

// A prior on one parameter as one more residual, in the same units as RssiResidual.
struct PriorResidual {
  double mean, sqrt_w;
  template <typename T>
  bool operator()(const T* v, T* residual) const {
    residual[0] = (v[0] - static_cast<T>(mean)) * sqrt_w;
    return true;
  }
};

// −2 log P(miss) as a residual √(−2 log P)·weight; P ≤ 1, and the small offset keeps the
// derivative finite where P → 1.
struct MissResidual {
  double x, y, h2, floor_dbm, sigma_db, q, weight;
  template <typename T>
  bool operator()(const T* p, const T* c, const T* n, T* residual) const {
    const T dx = p[0] - x, dy = p[1] - y;
    const T predicted = c[0] - static_cast<T>(5.0) * n[0] * log10(dx * dx + dy * dy + h2);
    const T z = (static_cast<T>(floor_dbm) - predicted) / sigma_db;
    const T prob = static_cast<T>(q) + static_cast<T>(1.0 - q) * static_cast<T>(0.5) *
                                           erfc(-z / static_cast<T>(1.4142135623730951));
    residual[0] = sqrt(static_cast<T>(-2.0) * log(prob) + static_cast<T>(1e-12)) * weight;
    return true;
  }
};

}  // namespace

constexpr double kZMax = 8.0, kZStep = 0.01;

MissModel::MissModel(double floor, double sigma, double q_miss)
    : floor_dbm(floor), sigma_db(sigma), q(q_miss) {
  const int n = static_cast<int>(2.0 * kZMax / kZStep) + 1;
  log_p.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double z = -kZMax + k * kZStep;
    log_p[static_cast<std::size_t>(k)] =
        std::log(q + (1.0 - q) * 0.5 * std::erfc(-z / 1.4142135623730951));
  }
}

double MissModel::LogP(double z) const {
  if (!(z > -kZMax)) return log_p.front();
  if (z >= kZMax) return log_p.back();
  const double u = (z + kZMax) / kZStep;
  const auto k = static_cast<std::size_t>(u);
  const double w = u - static_cast<double>(k);
  return k + 1 < log_p.size() ? log_p[k] + w * (log_p[k + 1] - log_p[k]) : log_p.back();
}

double MissLogLikelihood(std::span<const MissPoint> misses, double px, double py, double c,
                         double n, double h2, const MissModel& model) {
  double sum = 0.0;
  for (const MissPoint& m : misses) {
    const double r2 = (px - m.x) * (px - m.x) + (py - m.y) * (py - m.y) + h2;
    sum += model.LogP((model.floor_dbm - (c - 5.0 * n * std::log10(r2))) / model.sigma_db);
  }
  return sum;
}

std::vector<Bin> BinMeasurements(std::span<const Reading> readings, double bin_m) {
  std::map<std::pair<long long, long long>, Bin> bins;
  for (const Reading& m : readings) {
    const auto key = std::make_pair(CellKey(m.x_m, bin_m), CellKey(m.y_m, bin_m));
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

GroupSums SumsOf(std::span<const Bin> bins) {
  GroupSums g;
  for (const Bin& b : bins) {
    g.sr += b.rssi;
    g.srr += b.rssi * b.rssi;
  }
  g.sw = static_cast<double>(bins.size());
  return g;
}

// Constrained, penalised least squares of R = C − 10 n l. In β = −10 n the normal equations are
//   (Σ1 + w_c)·C + Σl·β = ΣR + w_c·c0,   Σl·C + (Σl² + w_n/100)·β = ΣRl + (w_n/100)·β0;
// the box on (n, C) is handled by clamping n, re-solving C, clamping C, re-solving n (convex).
FitAtPoint FitSums(const GroupSums& g, double sl, double sll, double srl, const JointSettings& s,
                   const Priors& pr) {
  const auto ssr_of = [&](double c, double n) {
    const double beta = -10.0 * n;
    const double ssr = g.srr - 2.0 * c * g.sr - 2.0 * beta * srl + c * c * g.sw +
                       2.0 * c * beta * sl + beta * beta * sll;
    return std::max(ssr, 0.0);
  };
  const double wb = pr.w_n / 100.0, beta0 = -10.0 * pr.n0;
  const double a11 = g.sw + pr.w_c, a12 = sl, a22 = sll + wb;
  const double b1 = g.sr + pr.w_c * pr.c0, b2 = srl + wb * beta0;
  const double det = a11 * a22 - a12 * a12;
  double n = det > 1e-12 * std::max(a11 * a22, 1e-300) ? -((a11 * b2 - a12 * b1) / det) / 10.0
             : pr.w_n > 0.0                            ? pr.n0
                                                       : 0.5 * (s.n_min + s.n_max);
  n = std::clamp(n, s.n_min, s.n_max);
  double c = a11 > 0.0 ? (b1 + 10.0 * n * sl) / a11 : 0.5 * (s.c_min_dbm + s.c_max_dbm);
  if (c < s.c_min_dbm || c > s.c_max_dbm) {
    c = std::clamp(c, s.c_min_dbm, s.c_max_dbm);
    n = a22 > 1e-12 ? -((b2 - sl * c) / a22) / 10.0 : n;
    n = std::clamp(n, s.n_min, s.n_max);
  }
  const double ssr = ssr_of(c, n);
  return {c, n, ssr, ssr + pr.Penalty(c, n)};
}

Refined RefineFit(std::span<const BinGroup> groups, double x0, double y0,
                  std::span<const double> start_c, std::span<const double> start_n,
                  const JointSettings& s, const GridSpec& spec, double h, bool want_information,
                  const MissModel& miss_model, double s_db) {
  Refined out;
  double p[2] = {x0, y0};
  std::vector<double> c(groups.size()), n(groups.size());
  ceres::Problem problem;
  problem.AddParameterBlock(p, 2);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    c[g] = std::clamp(start_c[g], s.c_min_dbm + 1e-6, s.c_max_dbm - 1e-6);
    n[g] = std::clamp(start_n[g], s.n_min + 1e-6, s.n_max - 1e-6);
    problem.AddParameterBlock(&c[g], 1);
    problem.AddParameterBlock(&n[g], 1);
    for (const Bin& b : groups[g].bins) {
      auto* cost = new ceres::AutoDiffCostFunction<RssiResidual, 1, 2, 1, 1>(
          new RssiResidual(b.x, b.y, b.rssi, h, s.robust_scale_db));
      ceres::LossFunction* loss =
          s.loss == RobustLoss::kCauchy
              ? static_cast<ceres::LossFunction*>(new ceres::CauchyLoss(1.0))
              : new ceres::HuberLoss(1.0);
      problem.AddResidualBlock(cost, loss, p, &c[g], &n[g]);
    }
    for (const MissPoint& m : groups[g].misses) {
      auto* cost = new ceres::AutoDiffCostFunction<MissResidual, 1, 2, 1, 1>(
          new MissResidual{m.x, m.y, h * h, miss_model.floor_dbm, miss_model.sigma_db, miss_model.q,
                           s_db / s.robust_scale_db});
      problem.AddResidualBlock(cost, nullptr, p, &c[g], &n[g]);
    }
    const Priors& pr = groups[g].priors;
    if (pr.w_n > 0.0) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorResidual, 1, 1>(
                                   new PriorResidual{pr.n0, std::sqrt(pr.w_n) / s.robust_scale_db}),
                               nullptr, &n[g]);
    }
    if (pr.w_c > 0.0) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorResidual, 1, 1>(
                                   new PriorResidual{pr.c0, std::sqrt(pr.w_c) / s.robust_scale_db}),
                               nullptr, &c[g]);
    }
    if (groups[g].bins.empty() && pr.w_n <= 0.0) problem.SetParameterBlockConstant(&n[g]);
    if (groups[g].bins.empty() && pr.w_c <= 0.0) problem.SetParameterBlockConstant(&c[g]);
    if (!problem.IsParameterBlockConstant(&n[g])) {
      problem.SetParameterLowerBound(&n[g], 0, s.n_min);
      problem.SetParameterUpperBound(&n[g], 0, s.n_max);
    }
    if (!problem.IsParameterBlockConstant(&c[g])) {
      problem.SetParameterLowerBound(&c[g], 0, s.c_min_dbm);
      problem.SetParameterUpperBound(&c[g], 0, s.c_max_dbm);
    }
  }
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
  // Information from the Jacobian of the (unweighted-by-loss) residuals at the solution, in
  // the parameter order (x, y, C_0, n_0, …).
  ceres::Problem::EvaluateOptions eval;
  eval.apply_loss_function = false;
  eval.parameter_blocks.push_back(p);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    eval.parameter_blocks.push_back(&c[g]);
    eval.parameter_blocks.push_back(&n[g]);
  }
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
  out.information = j.transpose() * j;
  return out;
}

}  // namespace apmap::locate::joint
