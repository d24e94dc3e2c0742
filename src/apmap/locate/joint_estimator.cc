#include "apmap/locate/joint_estimator.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "apmap/locate/grid_estimator.h"
#include "apmap/locate/joint_model.h"

namespace apmap::locate {
namespace {

using joint::Bin;
using joint::BinGroup;
using joint::FitAtPoint;
using joint::Priors;

constexpr double kPi = 3.141592653589793;
constexpr double kChi2TwoDof95 = 5.991464547107979;  // −2 ln 0.05: 95 % of a 2-D Gaussian
constexpr std::size_t kDenseProfileCells = 4096;     // smaller profile grids are evaluated densely
constexpr std::size_t kMinGroupBins = 3;             // a group's own (C, n) needs redundancy

// Priors n ~ N(n_prior, n_prior_std²), C ~ N(c_prior, c_prior_std²) as penalties in dB²:
// SSR/s² + (n − n0)²/σn² + (C − c0)²/σc², times s² with s the nominal shadowing.
Priors PriorsOf(const JointSettings& s, double c_prior_dbm, double c_prior_std_db) {
  Priors priors;
  if (std::isfinite(s.n_prior)) {
    priors.w_n = (s.prior_noise_db / s.n_prior_std) * (s.prior_noise_db / s.n_prior_std);
    priors.n0 = s.n_prior;
  }
  if (std::isfinite(c_prior_dbm)) {
    priors.w_c = (s.prior_noise_db / c_prior_std_db) * (s.prior_noise_db / c_prior_std_db);
    priors.c0 = c_prior_dbm;
  }
  return priors;
}

bool OnBound(double c, double n, const JointSettings& s) {
  return n <= s.n_min + 1e-3 || n >= s.n_max - 1e-3 || c <= s.c_min_dbm + 1e-3 ||
         c >= s.c_max_dbm - 1e-3;
}

// Area of the 95 % ellipse of a 2-D Gaussian with covariance cov.
double Area95(const Eigen::Matrix2d& cov) {
  return kPi * kChi2TwoDof95 * std::sqrt(std::max(cov.determinant(), 0.0));
}

// The bounding box of every group's readings (a zero box for none).
Box UnionBox(std::span<const JointGroup> input) {
  std::optional<Box> all;
  for (const JointGroup& g : input) {
    if (g.readings.empty()) continue;
    const Box b = BoundingBox(g.readings);
    if (!all) {
      all = b;
      continue;
    }
    all->min_x_m = std::min(all->min_x_m, b.min_x_m);
    all->max_x_m = std::max(all->max_x_m, b.max_x_m);
    all->min_y_m = std::min(all->min_y_m, b.min_y_m);
    all->max_y_m = std::max(all->max_y_m, b.max_y_m);
  }
  return all.value_or(Box{});
}

// Step 1: each group's bins (binned as it would be alone, so that the SSR of a shared fit
// compares with the groups' separate fits), within the near window, with its priors and
// misses. groups[k] is input[group_index[k]].
void BinGroups(std::span<const JointGroup> input, const JointSettings& s,
               std::vector<BinGroup>& groups, std::vector<std::size_t>& group_index) {
  for (std::size_t g = 0; g < input.size(); ++g) {
    double bin_m = s.bin_m;
    std::vector<Bin> bins = joint::BinMeasurements(input[g].readings, bin_m);
    while (bins.size() > s.max_bins) {
      bin_m *= 2.0;
      bins = joint::BinMeasurements(input[g].readings, bin_m);
    }
    if (s.near_window_db > 0.0 && !bins.empty()) {
      // Within the window of the strongest bin, but never fewer than the min_points strongest
      // bins: a loud AP heard mostly from afar keeps enough bins for a fit.
      std::vector<double> rssi;
      for (const Bin& b : bins) rssi.push_back(b.rssi);
      const auto keep = std::min(rssi.size(), static_cast<std::size_t>(s.min_points));
      std::nth_element(rssi.begin(), rssi.begin() + static_cast<std::ptrdiff_t>(keep - 1),
                       rssi.end(), std::greater<>());
      const double strongest =
          *std::max_element(rssi.begin(), rssi.begin() + static_cast<std::ptrdiff_t>(keep));
      const double floor = std::min(strongest - s.near_window_db, rssi[keep - 1]);
      std::erase_if(bins, [&](const Bin& b) { return b.rssi < floor; });
    }
    // A second BSSID with too few bins of its own is left out rather than fitted on nothing.
    if (bins.empty() || (input.size() > 1 && bins.size() < kMinGroupBins)) continue;
    const double c_prior =
        std::isfinite(input[g].c_prior_dbm) ? input[g].c_prior_dbm : s.c_prior_dbm;
    const double c_std = input[g].c_prior_std_db > 0.0 ? input[g].c_prior_std_db : s.c_prior_std_db;
    groups.push_back({std::move(bins), {}, PriorsOf(s, c_prior, c_std), {}});
    if (s.negative_information) {
      groups.back().misses.assign(input[g].misses.begin(), input[g].misses.end());
    }
    groups.back().sums = joint::SumsOf(groups.back().bins);
    group_index.push_back(g);
  }
}

// cost: data + priors, in dB²; miss_ll: log-likelihood of the misses; search: the value
// searched, cost − 2σ²·miss_ll with the nominal σ (the fitted s is known only afterwards).
struct CellFit {
  double ssr = 0.0, cost = 0.0, miss_ll = 0.0, search = 0.0;
};

// Step 2's model: per group the closed-form (C, n) at a position; a cell's cost is the sum
// over groups. The bins are held as arrays, so that the log-distances of one cell are one
// vectorised Eigen expression (the profile grid's cost is nearly all in these logarithms).
class Profile {
 public:
  Profile(const std::vector<BinGroup>& groups, const JointSettings& s, double h2,
          const joint::MissModel& miss_model)
      : groups_(groups), s_(s), h2_(h2), miss_model_(miss_model) {
    Eigen::Index most_bins = 0;
    for (const BinGroup& g : groups) {
      const auto count = static_cast<Eigen::Index>(g.bins.size());
      Arrays a{Eigen::ArrayXd(count), Eigen::ArrayXd(count), Eigen::ArrayXd(count)};
      for (Eigen::Index k = 0; k < count; ++k) {
        const Bin& b = g.bins[static_cast<std::size_t>(k)];
        a.x[k] = b.x;
        a.y[k] = b.y;
        a.rssi[k] = b.rssi;
      }
      arrays_.push_back(std::move(a));
      most_bins = std::max(most_bins, count);
    }
    log_r_.resize(most_bins);
  }

  FitAtPoint FitGroup(std::size_t g, double px, double py) {
    const Arrays& a = arrays_[g];
    auto l = log_r_.head(a.x.size());
    l = ((px - a.x).square() + (py - a.y).square() + h2_).log() * half_inv_ln10_;
    return joint::FitSums(groups_[g].sums, l.sum(), l.square().sum(), (a.rssi * l).sum(), s_,
                          groups_[g].priors);
  }

  CellFit FitCell(double px, double py) {
    CellFit cell;
    for (std::size_t k = 0; k < groups_.size(); ++k) {
      const FitAtPoint f = FitGroup(k, px, py);
      cell.ssr += f.ssr;
      cell.cost += f.cost;
      if (!groups_[k].misses.empty()) {
        cell.miss_ll +=
            joint::MissLogLikelihood(groups_[k].misses, px, py, f.c, f.n, h2_, miss_model_);
      }
    }
    cell.search = cell.cost - 2.0 * s_.prior_noise_db * s_.prior_noise_db * cell.miss_ll;
    return cell;
  }

 private:
  struct Arrays {
    Eigen::ArrayXd x, y, rssi;
  };
  const double half_inv_ln10_ = 0.5 / std::log(10.0);
  const std::vector<BinGroup>& groups_;
  const JointSettings& s_;
  const double h2_;
  const joint::MissModel& miss_model_;
  std::vector<Arrays> arrays_;
  Eigen::ArrayXd log_r_;  // scratch: log10 r of each bin (r² = d² + h²)
};

std::size_t CellIndex(const GridSpec& spec, int i, int j) {
  return static_cast<std::size_t>(j) * static_cast<std::size_t>(spec.nx) +
         static_cast<std::size_t>(i);
}

// Step 2, dense: every cell of the profile grid. Returns the best cell's index.
std::size_t SearchDense(Profile& profile, const GridSpec& spec, std::vector<CellFit>& fits) {
  std::size_t best = 0;
  for (int j = 0; j < spec.ny; ++j) {
    for (int i = 0; i < spec.nx; ++i) {
      const std::size_t k = CellIndex(spec, i, j);
      fits[k] = profile.FitCell(spec.X(i), spec.Y(j));
      if (fits[k].search < fits[best].search) best = k;
    }
  }
  return best;
}

// Step 2, coarse-to-fine: one cell per f×f block first (its centre cell); blocks whose coarse
// log-likelihood is within coarse_window of the coarse best, and their 8 neighbours, are then
// evaluated cell by cell. Every other cell keeps its block's value, so it weighs
// < e^−coarse_window of the maximum in A and the 95 % region (the profile L is smooth on the
// scale of h and of the bin spacing, ≥ f·res here). Returns the best cell's index.
std::size_t SearchCoarseToFine(Profile& profile, const GridSpec& spec, const JointSettings& s,
                               int dof, bool any_misses, std::vector<CellFit>& fits) {
  const int f = s.coarse_factor;
  const int bx = (spec.nx + f - 1) / f, by = (spec.ny + f - 1) / f;
  const auto block = [&](int ci, int cj) {
    return static_cast<std::size_t>(cj) * static_cast<std::size_t>(bx) +
           static_cast<std::size_t>(ci);
  };
  std::vector<CellFit> coarse(static_cast<std::size_t>(bx) * static_cast<std::size_t>(by));
  std::size_t coarse_best = 0;
  for (int cj = 0; cj < by; ++cj) {
    for (int ci = 0; ci < bx; ++ci) {
      const std::size_t k = block(ci, cj);
      coarse[k] = profile.FitCell(spec.X(std::min(ci * f + f / 2, spec.nx - 1)),
                                  spec.Y(std::min(cj * f + f / 2, spec.ny - 1)));
      if (coarse[k].search < coarse[coarse_best].search) coarse_best = k;
    }
  }
  const double nominal_s2 = s.prior_noise_db * s.prior_noise_db;
  const double s2_coarse = std::max(coarse[coarse_best].ssr / dof, 0.25);
  const double window_s2 = any_misses ? std::max(s2_coarse, nominal_s2) : s2_coarse;
  const double limit = coarse[coarse_best].search + 2.0 * window_s2 * s.coarse_window;
  // A flat likelihood (a weak AP) would refine nearly every block although its region spans
  // many blocks anyway: then only the max_refined_blocks best are refined (ties by index).
  std::vector<std::size_t> candidates;
  for (std::size_t k = 0; k < coarse.size(); ++k) {
    if (coarse[k].search <= limit) candidates.push_back(k);
  }
  if (candidates.size() > s.max_refined_blocks) {
    std::nth_element(candidates.begin(),
                     candidates.begin() + static_cast<std::ptrdiff_t>(s.max_refined_blocks),
                     candidates.end(), [&](std::size_t a, std::size_t b) {
                       return coarse[a].search < coarse[b].search ||
                              (coarse[a].search == coarse[b].search && a < b);
                     });
    candidates.resize(s.max_refined_blocks);
  }
  std::vector<char> refine(coarse.size(), 0);
  for (std::size_t k : candidates) {
    const int ci = static_cast<int>(k % static_cast<std::size_t>(bx));
    const int cj = static_cast<int>(k / static_cast<std::size_t>(bx));
    for (int dj = std::max(cj - 1, 0); dj <= std::min(cj + 1, by - 1); ++dj) {
      for (int di = std::max(ci - 1, 0); di <= std::min(ci + 1, bx - 1); ++di) {
        refine[block(di, dj)] = 1;
      }
    }
  }
  std::size_t best = 0;
  bool have_best = false;
  for (int j = 0; j < spec.ny; ++j) {
    for (int i = 0; i < spec.nx; ++i) {
      const std::size_t c = block(i / f, j / f), k = CellIndex(spec, i, j);
      if (!refine[c]) {
        fits[k] = coarse[c];
        continue;
      }
      fits[k] = profile.FitCell(spec.X(i), spec.Y(j));
      if (!have_best || fits[k].search < fits[best].search) {
        best = k;
        have_best = true;
      }
    }
  }
  return best;
}

// Step 4: ill_conditioned cleared (and reason emptied) only when no (C, n) is at its bound and
// the position standard deviation is within max_position_std_m.
void ClassifyConditioning(JointEstimate& est, const std::vector<double>& c,
                          const std::vector<double>& n, const JointSettings& s) {
  bool n_at_bound = false, c_at_bound = false;
  for (std::size_t g = 0; g < c.size(); ++g) {
    n_at_bound = n_at_bound || n[g] <= s.n_min + 1e-3 || n[g] >= s.n_max - 1e-3;
    c_at_bound = c_at_bound || c[g] <= s.c_min_dbm + 1e-3 || c[g] >= s.c_max_dbm - 1e-3;
  }
  if (n_at_bound || c_at_bound) {
    est.reason = n_at_bound ? "n at its bound" : "C at its bound";
  } else if (!(est.position_std_m <= s.max_position_std_m)) {
    est.reason = "position poorly determined";
  } else {
    est.ill_conditioned = false;
    est.reason.clear();
  }
}

// Step 4b, model discrepancy: indoor misfit is spatially structured (a shelf, a wall), so it
// does not average out over the bins: one residual standard deviation at the nearest bin is
// treated as a systematic error and mapped to metres through the model's slope there,
// |dR/dr| = 10 n / (r ln 10). Returns that σ in m.
double ModelErrorM(const std::vector<BinGroup>& groups, const std::vector<double>& n, double x,
                   double y, double h2, double residual_std_db) {
  double d2_min = 1e300, n_near = n[0];
  for (std::size_t g = 0; g < groups.size(); ++g) {
    for (const Bin& b : groups[g].bins) {
      const double d2 = (b.x - x) * (b.x - x) + (b.y - y) * (b.y - y);
      if (d2 < d2_min) {
        d2_min = d2;
        n_near = n[g];
      }
    }
  }
  const double r_near = std::sqrt(d2_min + h2);
  return residual_std_db * r_near * std::log(10.0) / (10.0 * n_near);
}

// Step 5, sector jackknife: the bins in one bearing sector around the estimate are left out
// at a time and the fit refined again; the spread shows how much the estimate rests on one
// direction (one-sided geometry, one obstructed side), which the likelihood alone cannot see.
// Returns the 95 % area of the leave-out positions, 0 with fewer than 3 of them.
double JackknifeArea95(const std::vector<BinGroup>& groups, const joint::Refined& fit,
                       const std::vector<double>& c, const std::vector<double>& n,
                       const JointSettings& s, const GridSpec& spec, double h, int points,
                       const joint::MissModel& miss_model, double s_db) {
  constexpr double kTwoPi = 2.0 * kPi;
  const int sectors = s.jackknife_sectors;
  const auto sector_of = [&](const Bin& b) {
    const double bearing = std::atan2(b.y - fit.y, b.x - fit.x) + kPi;  // [0, 2π]
    return std::min(static_cast<int>(bearing / kTwoPi * sectors), sectors - 1);
  };
  std::vector<Eigen::Vector2d> leave_outs;
  std::vector<BinGroup> subset(groups.size());
  for (int k = 0; k < sectors; ++k) {
    int kept = 0;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      subset[g].priors = groups[g].priors;
      subset[g].misses = groups[g].misses;
      subset[g].bins.clear();
      for (const Bin& b : groups[g].bins) {
        if (sector_of(b) != k) subset[g].bins.push_back(b);
      }
      kept += static_cast<int>(subset[g].bins.size());
    }
    if (kept == points || kept < s.min_points) continue;
    const joint::Refined r =
        joint::RefineFit(subset, fit.x, fit.y, c, n, s, spec, h, false, miss_model, s_db);
    if (r.usable) leave_outs.emplace_back(r.x, r.y);
  }
  if (leave_outs.size() < 3) return 0.0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& q : leave_outs) mean += q;
  mean /= static_cast<double>(leave_outs.size());
  Eigen::Matrix2d cov_j = Eigen::Matrix2d::Zero();
  for (const auto& q : leave_outs) cov_j += (q - mean) * (q - mean).transpose();
  const double m = static_cast<double>(leave_outs.size());
  cov_j *= (m - 1.0) / m;
  return Area95(cov_j);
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
  if (!(miss_probability > 0.0 && miss_probability < 1.0)) {
    throw std::invalid_argument("joint: miss_probability in (0, 1) required");
  }
  if (!(n_prior_std > 0.0) || !(c_prior_std_db > 0.0) || !(prior_noise_db > 0.0)) {
    throw std::invalid_argument("joint: prior standard deviations and prior_noise_db > 0 required");
  }
  if (!(robust_scale_db > 0.0) || min_points < 4 || !(max_position_std_m > 0.0) || max_bins < 8 ||
      max_cells < 100) {
    throw std::invalid_argument("joint: robust scale > 0, min_points >= 4, max std > 0");
  }
}

JointEstimate EstimateJoint(std::span<const Reading> readings, const JointSettings& s,
                            bool keep_grid) {
  const JointGroup group{readings, {}, s.c_prior_dbm};
  return EstimateJoint(std::span<const JointGroup>(&group, 1), s, keep_grid);
}

JointEstimate EstimateJoint(std::span<const Measurement> measurements, const JointSettings& s,
                            bool keep_grid) {
  return EstimateJoint(ToReadings(measurements), s, keep_grid);
}

JointEstimate EstimateJoint(std::span<const JointGroup> input, const JointSettings& s,
                            bool keep_grid) {
  JointEstimate est;
  est.group_c_dbm.assign(input.size(), kNoValue);
  est.group_n.assign(input.size(), kNoValue);
  // The groups' readings are not copied into one: an AP can have millions of them.
  bool any_readings = false;
  for (const JointGroup& g : input) any_readings = any_readings || !g.readings.empty();
  if (!any_readings) {
    est.reason = "no measurements";
    return est;
  }
  // --- 1. bins, per group ------------------------------------------------------------------
  std::vector<BinGroup> groups;
  std::vector<std::size_t> group_index;
  BinGroups(input, s, groups, group_index);
  if (groups.empty()) {
    est.reason = "too few distinct positions";
    return est;
  }
  for (const BinGroup& g : groups) est.points += static_cast<int>(g.bins.size());
  if (est.points < s.min_points) {
    // With fewer distinct places than that the profile is nearly flat (one or two bins fit
    // almost any cell exactly) and its maximum is an arbitrary cell, possibly a grid corner
    // far from every reading: no position at all, the caller falls back.
    est.reason = "too few distinct positions";
    return est;
  }
  bool any_misses = false;
  for (const BinGroup& g : groups) any_misses = any_misses || !g.misses.empty();
  double floor_dbm = s.miss_floor_dbm;
  if (!std::isfinite(floor_dbm)) {  // no receiver floor given: this AP's weakest reading
    floor_dbm = 0.0;
    for (const JointGroup& g : input) {
      for (const Reading& m : g.readings) floor_dbm = std::min(floor_dbm, m.rssi_dbm);
    }
  }
  const joint::MissModel miss_model(floor_dbm, s.prior_noise_db,
                                    any_misses ? s.miss_probability : 0.5);
  const int unknowns = 2 + 2 * static_cast<int>(groups.size());
  const double h2 = std::max(s.height_offset_m * s.height_offset_m, 1e-6);

  // --- 2. profile grid ---------------------------------------------------------------------
  const Box box = UnionBox(input);
  const double wx = box.max_x_m - box.min_x_m + 2.0 * s.margin_m;
  const double wy = box.max_y_m - box.min_y_m + 2.0 * s.margin_m;
  const double res =
      std::max(s.res_m, std::sqrt(wx * wy / static_cast<double>(s.max_cells)) * 1.01);
  const GridSpec spec = MakeGridSpec(box, s.margin_m, res, s.max_cells * 2);
  if (spec.empty()) {
    est.reason = "profile grid too large";
    return est;
  }
  Profile profile(groups, s, h2, miss_model);
  const int dof = std::max(est.points - unknowns, 1);
  std::vector<CellFit> fits(spec.size());
  const std::size_t best = s.coarse_factor <= 1 || spec.size() <= kDenseProfileCells
                               ? SearchDense(profile, spec, fits)
                               : SearchCoarseToFine(profile, spec, s, dof, any_misses, fits);
  const double s2 = std::max(fits[best].ssr / dof, 0.25);  // ≥ (0.5 dB)²: 1 dB quantisation
  Grid grid;
  grid.spec = spec;
  grid.values.resize(spec.size());
  for (std::size_t k = 0; k < fits.size(); ++k) {
    grid.values[k] = -fits[k].cost / (2.0 * s2) + fits[k].miss_ll;
  }
  GridEstimate summary = SummariseGrid(std::move(grid), Fusion::kLogLikelihood, 0.75, 0.95);
  est.ok = summary.ok;
  est.grid_x_m = est.x_m = summary.x_m;
  est.grid_y_m = est.y_m = summary.y_m;
  std::vector<double> c(groups.size()), n(groups.size());
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const FitAtPoint fit = profile.FitGroup(g, est.x_m, est.y_m);
    c[g] = fit.c;
    n[g] = fit.n;
    est.grid_at_bound = est.grid_at_bound || OnBound(fit.c, fit.n, s);
  }
  const auto report_parameters = [&]() {
    for (std::size_t g = 0; g < groups.size(); ++g) {
      est.group_c_dbm[group_index[g]] = c[g];
      est.group_n[group_index[g]] = n[g];
    }
    est.c_dbm = c[0];
    est.n = n[0];
  };
  report_parameters();
  est.residual_std_db = std::sqrt(fits[best].ssr / dof);
  est.ssr_db2 = fits[best].ssr;
  est.unknowns = unknowns;
  est.a_m2 = summary.a_m2;
  est.area95_m2 = summary.area95_m2;
  est.r95_m = summary.r95_m;
  if (keep_grid) est.grid = std::move(summary.grid);
  if (!est.ok) {
    est.reason = "profile grid failed";
    return est;
  }
  if (!s.refine) {
    est.reason = "not refined";
    return est;
  }

  // --- 3. robust refinement ------------------------------------------------------------------
  const double h = std::sqrt(h2);
  const joint::Refined fit = joint::RefineFit(groups, est.x_m, est.y_m, c, n, s, spec, h,
                                              /*want_information=*/true, miss_model, std::sqrt(s2));
  if (!fit.usable) {
    est.reason = "refinement failed";
    return est;
  }
  c = fit.c;
  n = fit.n;
  est.x_m = fit.x;
  est.y_m = fit.y;
  report_parameters();
  // --- 4. conditioning and the position covariance --------------------------------------------
  Eigen::FullPivLU<Eigen::MatrixXd> lu(fit.information);
  if (fit.information.cols() != unknowns || lu.rank() < unknowns || lu.rcond() < 1e-12) {
    est.reason = "singular normal equations";
    return est;
  }
  // Residuals are in units of robust_scale_db: covariance = (JᵀJ)⁻¹ · (s/scale)².
  const double scaled_s2 = s2 / (s.robust_scale_db * s.robust_scale_db);
  const Eigen::Matrix2d cov = lu.inverse().topLeftCorner(2, 2) * scaled_s2;
  est.position_std_m = std::sqrt(std::max(cov.eigenvalues().real().maxCoeff(), 0.0));
  ClassifyConditioning(est, c, n, s);
  const auto widen = [&](double area) {
    if (area > est.area95_m2) {
      est.area95_m2 = area;
      est.r95_m = std::sqrt(area / kPi);
    }
  };
  if (s.model_error) {  // --- 4b. model discrepancy
    const double sigma_model = ModelErrorM(groups, n, fit.x, fit.y, h2, est.residual_std_db);
    est.model_error_m = sigma_model;
    widen(Area95(cov + Eigen::Matrix2d::Identity() * sigma_model * sigma_model));
  }
  if (s.jackknife_sectors > 0) {  // --- 5. sector jackknife
    const double area =
        JackknifeArea95(groups, fit, c, n, s, spec, h, est.points, miss_model, std::sqrt(s2));
    if (area > 0.0) {
      est.jackknife_area95_m2 = area;
      widen(area);
    }
  }
  return est;
}

}  // namespace apmap::locate
