#include "apmap/position/scan_locator.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "apmap/position/scan_likelihood_batch.h"

namespace apmap::position {
namespace {

constexpr double kR95PerSigma = 2.4477468306808161;  // 2-D Gaussian: √(−2 ln 0.05)

struct Reading {
  std::size_t ap = 0;
  double rssi_dbm = 0.0, age_s = 0.0;
};

struct Box {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0;
  double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
  void Add(double x, double y) {
    x0 = std::min(x0, x);
    y0 = std::min(y0, y);
    x1 = std::max(x1, x);
    y1 = std::max(y1, y);
  }
  bool empty() const { return !(x1 >= x0); }
  void Grow(double m) { x0 -= m, y0 -= m, x1 += m, y1 += m; }
  double area() const { return (x1 - x0) * (y1 - y0); }
  // Distance from (x, y) to the box, 0 inside.
  double Distance(double x, double y) const {
    const double dx = std::max({x0 - x, 0.0, x - x1}), dy = std::max({y0 - y, 0.0, y - y1});
    return std::hypot(dx, dy);
  }
};

struct Cell {
  double x_m, y_m, size_m, ll;
};

// The candidate floor as the likelihood sees it: known floor f, or "unknown" (Δ = 0 for all).
struct Floor {
  bool known = false;
  int number = 0;
  bool Holds(const ResolvedAp& a) const { return !known || !a.has_floor || a.floor == number; }
  int Separation(const ResolvedAp& a) const {
    return known && a.has_floor ? std::abs(a.floor - number) : 0;
  }
};

RingTerm MakeTerm(const ResolvedAp& a, const Floor& floor, const LikelihoodSettings& s,
                  double age_s) {
  return MakeRingTerm(a, floor.Separation(a), s, age_s);
}

// σ̄_p, the map's common error: the mean position σ of the used APs weighted by the position
// information each reading carries at the fix, (∂μ/∂d)² / σ_i² = ω s² d² / ((d² + σ_p²)² σ_i²).
double CommonMapSigma(const ApMap& map, const std::vector<Reading>& readings,
                      const std::vector<int>& heard_per_site, const Floor& floor,
                      const ScanSettings& settings, const Fix& fix) {
  double info = 0.0, info_sigma = 0.0;
  for (const Reading& r : readings) {
    const ResolvedAp& a = map.ap(r.ap);
    const RingTerm t = MakeTerm(a, floor, settings.likelihood, 0.0);
    const double dx = fix.x_m - t.x_m, dy = fix.y_m - t.y_m;
    const double d2 = dx * dx + dy * dy + t.vertical2;
    double mu = 0.0, var = 0.0;
    RingMeanAndVariance(t, fix.x_m, fix.y_m, mu, var);
    const double q = d2 + t.var_pos;
    const double i = t.slope2 * d2 / (q * q * var) / heard_per_site[a.site];
    info += i;
    info_sigma += i * a.sigma_pos_m;
  }
  return info > 0.0 ? info_sigma / info : 0.0;
}

// χ² and ν of the readings at the fix (scan_locator.h): z_i = (R_i − b̂ − μ_i) / σ_i,
// site-weighted, z_i² ≤ kMaxZ2, ν = max(1, Σ ω_i − 3): x, y and b̂ were fitted (− 2 without
// the offset, ρ = 0).
struct Misfit {
  double chi2 = 0.0, dof = 1.0;
};

Misfit ScanMisfit(const ApMap& map, const std::vector<Reading>& readings,
                  const std::vector<int>& heard_per_site, const Floor& floor,
                  const ScanSettings& settings, const Fix& fix) {
  constexpr double kMaxZ2 = 25.0;
  const double offset_var = settings.likelihood.shadowing_correlation *
                            settings.likelihood.sigma_rssi_db * settings.likelihood.sigma_rssi_db;
  const auto residual = [&](const Reading& r, double& weight, double& var) {
    const ResolvedAp& a = map.ap(r.ap);
    double mu = 0.0;
    RingMeanAndVariance(MakeTerm(a, floor, settings.likelihood, r.age_s), fix.x_m, fix.y_m, mu,
                        var);
    weight = 1.0 / heard_per_site[a.site];
    return r.rssi_dbm - mu;
  };
  double sites = 0.0, sum_wr = 0.0, sum_w = offset_var > 0.0 ? 1.0 / offset_var : 0.0;
  for (const Reading& r : readings) {
    double w = 0.0, var = 0.0;
    const double e = residual(r, w, var);
    sites += w, sum_wr += w * e / var, sum_w += w / var;
  }
  const double offset_db = offset_var > 0.0 ? sum_wr / sum_w : 0.0;
  double chi2 = 0.0;
  for (const Reading& r : readings) {
    double w = 0.0, var = 0.0;
    const double z = residual(r, w, var) - offset_db;
    chi2 += w * std::min(z * z / var, kMaxZ2);
  }
  return {chi2, std::max(1.0, sites - (offset_var > 0.0 ? 3.0 : 2.0))};
}

// The 99 % quantile of χ² with ν degrees of freedom (Wilson & Hilferty 1931: (χ²/ν)^(1/3) is
// nearly normal with mean 1 − 2/(9ν) and variance 2/(9ν); within 1 % of the exact quantile for
// ν ≥ 1).
double ChiSquareQuantile99(double dof) {
  constexpr double kZ99 = 2.3263478740408408;
  const double v = 2.0 / (9.0 * dof);
  const double c = 1.0 - v + kZ99 * std::sqrt(v);
  return dof * c * c * c;
}

// Everything one floor's search needs (its term vectors are the locator's buffers).
struct FloorProblem {
  Floor floor;
  Box box;
  double prior_area_m2 = 1.0;
  std::vector<RingTerm> heard, unheard;
};

double LogEvidence(const std::vector<Cell>& leaves, double prior_area_m2) {
  double max_ll = -std::numeric_limits<double>::infinity();
  for (const Cell& c : leaves) max_ll = std::max(max_ll, c.ll);
  double sum = 0.0;
  for (const Cell& c : leaves) sum += std::exp(c.ll - max_ll) * c.size_m * c.size_m;
  return max_ll + std::log(sum) - std::log(prior_area_m2);
}

}  // namespace

// The locator's buffers: cleared, never shrunk, between calls.
struct ScanLocator::Workspace {
  std::vector<Reading> readings;
  // Per map AP: its reading's index in readings while a scan is read, else kNoReading.
  static constexpr std::size_t kNoReading = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> reading_of_ap;
  std::vector<char> site_heard;
  std::vector<int> heard_per_site;
  std::vector<Floor> floors;
  // Prior extent of each floor of the map (and of the unknown floor): fixed by the map.
  std::vector<std::pair<Floor, Box>> extents;
  FloorProblem problem;
  std::vector<std::pair<double, RingTerm>> candidates;
  std::vector<Cell> level, next, leaves, best_leaves;
  std::vector<double> mass, dist;
  std::vector<std::size_t> order;
  std::vector<double> cell_x, cell_y, cell_ll;  // one level's cell centres for the batch
  ScanLikelihoodModel model;
  ScanLikelihoodBatch batch;

  explicit Workspace(const LikelihoodSettings& s) : model(s), batch(model) {}
  // cells[k].ll for every cell, from the batch (its terms set to problem's).
  void CellLogLikelihoods(std::vector<Cell>& cells) {
    cell_x.resize(cells.size());
    cell_y.resize(cells.size());
    cell_ll.resize(cells.size());
    for (std::size_t k = 0; k < cells.size(); ++k)
      cell_x[k] = cells[k].x_m, cell_y[k] = cells[k].y_m;
    batch.Evaluate(cell_x, cell_y, cell_ll);
    for (std::size_t k = 0; k < cells.size(); ++k) cells[k].ll = cell_ll[k];
  }

  const Box& ExtentOf(const Floor& f) const {
    for (const auto& [floor, box] : extents) {
      if (floor.known == f.known && floor.number == f.number) return box;
    }
    return extents.front().second;  // not reached: every candidate floor is a map floor
  }
  void UnheardTerms(const ApMap& map, const ScanSettings& s);
  void Search(const ScanSettings& s);
  void Summarise(Fix& fix);
};

// Unheard sites whose loudest BSSID could reach the box above the threshold (μ + 2σ at the
// box's nearest point), the loudest first, at most max_unheard_sites, into problem.unheard.
void ScanLocator::Workspace::UnheardTerms(const ApMap& map, const ScanSettings& s) {
  const LikelihoodSettings& ls = s.likelihood;
  const FloorProblem& p = problem;
  candidates.clear();
  for (std::size_t site = 0; site < map.site_count(); ++site) {
    if (site_heard[site]) continue;
    RingTerm best;
    double best_mu = -std::numeric_limits<double>::infinity();
    for (std::size_t member : map.site_members(site)) {
      const RingTerm t = MakeTerm(map.ap(member), p.floor, ls, 0.0);
      const double d_m = p.box.Distance(t.x_m, t.y_m);
      double mu = 0.0, var = 0.0;
      RingMeanAndVariance(t, t.x_m + d_m, t.y_m, mu, var);
      mu += 2.0 * std::sqrt(var);
      if (mu > best_mu) best_mu = mu, best = t;
    }
    if (best_mu > ls.detection_threshold_dbm) candidates.emplace_back(best_mu, best);
  }
  const std::size_t keep = std::min(candidates.size(), s.max_unheard_sites);
  std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(keep),
                    candidates.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  problem.unheard.clear();
  for (std::size_t k = 0; k < keep; ++k) problem.unheard.push_back(candidates[k].second);
}

// Coarse grid, then the keep_cells best cells split 4 × 4 per level down to res_m; the leaves
// (they tile the box) into leaves.
void ScanLocator::Workspace::Search(const ScanSettings& s) {
  const FloorProblem& p = problem;
  batch.SetTerms(p.heard, p.unheard);
  double size_m = s.coarse_m;
  const double w = p.box.x1 - p.box.x0, h = p.box.y1 - p.box.y0;
  while ((std::ceil(w / size_m)) * (std::ceil(h / size_m)) >
         static_cast<double>(s.max_coarse_cells)) {
    size_m *= 1.25;
  }
  const int nx = std::max(1, static_cast<int>(std::ceil(w / size_m)));
  const int ny = std::max(1, static_cast<int>(std::ceil(h / size_m)));
  level.clear();
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double x = p.box.x0 + (i + 0.5) * size_m, y = p.box.y0 + (j + 0.5) * size_m;
      level.push_back({x, y, size_m, 0.0});
    }
  }
  CellLogLikelihoods(level);
  leaves.clear();
  const auto by_ll = [](const Cell& a, const Cell& b) { return a.ll > b.ll; };
  while (size_m > s.res_m * (1.0 + 1e-9)) {
    const std::size_t keep = std::min(level.size(), s.keep_cells);
    std::partial_sort(level.begin(), level.begin() + static_cast<std::ptrdiff_t>(keep), level.end(),
                      by_ll);
    leaves.insert(leaves.end(), level.begin() + static_cast<std::ptrdiff_t>(keep), level.end());
    next.clear();
    const double child_m = size_m / 4.0;
    for (std::size_t k = 0; k < keep; ++k) {
      const Cell& c = level[k];
      for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
          const double x = c.x_m + (i - 1.5) * child_m, y = c.y_m + (j - 1.5) * child_m;
          next.push_back({x, y, child_m, 0.0});
        }
      }
    }
    CellLogLikelihoods(next);
    level.swap(next);
    size_m = child_m;
  }
  leaves.insert(leaves.end(), level.begin(), level.end());
}

// Posterior mean, HPD area and the 95 % quantile of the distance from the mean, of best_leaves.
void ScanLocator::Workspace::Summarise(Fix& fix) {
  const std::vector<Cell>& cells = best_leaves;
  double max_ll = -std::numeric_limits<double>::infinity();
  for (const Cell& c : cells) max_ll = std::max(max_ll, c.ll);
  mass.resize(cells.size());
  double total = 0.0, mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const Cell& c = cells[k];
    mass[k] = std::exp(c.ll - max_ll) * c.size_m * c.size_m;
    total += mass[k];
    mx += mass[k] * c.x_m;
    my += mass[k] * c.y_m;
  }
  fix.x_m = mx / total;
  fix.y_m = my / total;

  order.resize(cells.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return cells[a].ll > cells[b].ll; });
  double acc = 0.0, area = 0.0;
  for (std::size_t k : order) {
    if (acc >= 0.95 * total) break;
    acc += mass[k];
    area += cells[k].size_m * cells[k].size_m;
  }
  fix.area95_m2 = area;

  dist.resize(cells.size());
  for (std::size_t k = 0; k < cells.size(); ++k) {
    dist[k] = std::hypot(cells[k].x_m - fix.x_m, cells[k].y_m - fix.y_m);
  }
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return dist[a] < dist[b]; });
  acc = 0.0;
  double radial_m = 0.0;
  for (std::size_t k : order) {
    acc += mass[k];
    radial_m = dist[k];
    if (acc >= 0.95 * total) break;
  }
  fix.r95_m = std::max(radial_m, std::sqrt(area / M_PI));
}

void Validate(const ScanSettings& s) {
  Validate(s.likelihood);
  if (s.max_heard_sites < 1 || !(s.margin_m > 0.0) || !(s.coarse_m > 0.0) || !(s.res_m > 0.0) ||
      s.res_m > s.coarse_m || s.max_coarse_cells < 1 || s.keep_cells < 1 ||
      !(s.discrepancy_sigma_m >= 0.0) ||
      !std::isfinite(s.margin_m + s.coarse_m + s.discrepancy_sigma_m) ||
      !(s.ambiguous_floor_probability >= 0.0 && s.ambiguous_floor_probability <= 1.0)) {
    throw std::invalid_argument(
        "ScanSettings: need max_heard_sites >= 1, margin_m > 0, 0 < res_m <= coarse_m, "
        "max_coarse_cells >= 1, keep_cells >= 1, discrepancy_sigma_m >= 0, "
        "ambiguous_floor_probability in [0, 1]");
  }
}

namespace {

const ScanSettings& Validated(const ScanSettings& settings) {
  Validate(settings);
  return settings;
}

}  // namespace

ScanLocator::ScanLocator(const ApMap& map, const ScanSettings& settings)
    : map_(map),
      settings_(Validated(settings)),
      work_(std::make_unique<Workspace>(settings_.likelihood)) {
  Workspace& w = *work_;
  // Sized for the map and the settings' bounds: a coarse level, the split levels of the keep
  // cells (16 per kept cell; ≤ 8 levels from a 2 m cell to a 0.5 m one and a box grown 4⁶ ×).
  w.readings.reserve(map.size());
  w.reading_of_ap.assign(map.size(), Workspace::kNoReading);
  w.site_heard.assign(map.site_count(), 0);
  w.heard_per_site.assign(map.site_count(), 0);
  w.floors.reserve(map.floors().size() + 1);
  // The heard terms: at most the BSSIDs of the max_heard_sites largest sites.
  std::vector<std::size_t> site_sizes(map.site_count());
  for (std::size_t site = 0; site < map.site_count(); ++site) {
    site_sizes[site] = map.site_members(site).size();
  }
  const std::size_t largest = std::min(site_sizes.size(), settings_.max_heard_sites);
  std::partial_sort(site_sizes.begin(), site_sizes.begin() + static_cast<std::ptrdiff_t>(largest),
                    site_sizes.end(), std::greater<>());
  const std::size_t max_heard_terms =
      std::accumulate(site_sizes.begin(), site_sizes.begin() + static_cast<std::ptrdiff_t>(largest),
                      std::size_t{0});
  w.problem.heard.reserve(max_heard_terms);
  w.batch.Reserve(max_heard_terms, settings_.max_unheard_sites);
  w.problem.unheard.reserve(settings_.max_unheard_sites);
  w.candidates.reserve(map.site_count());
  const std::size_t split = 16 * settings_.keep_cells;
  const std::size_t cells = settings_.max_coarse_cells + 8 * split;
  for (auto* v : {&w.level, &w.next}) v->reserve(std::max(settings_.max_coarse_cells, split));
  for (auto* v : {&w.cell_x, &w.cell_y, &w.cell_ll}) {
    v->reserve(std::max(settings_.max_coarse_cells, split));
  }
  for (auto* v : {&w.leaves, &w.best_leaves}) v->reserve(cells);
  w.mass.reserve(cells);
  w.dist.reserve(cells);
  w.order.reserve(cells);
  // The prior area of each candidate floor: the floor's AP extent plus the margin.
  std::vector<Floor> all_floors;
  for (int f : map.floors()) all_floors.push_back({true, f});
  if (all_floors.empty()) all_floors.push_back({});
  for (const Floor& floor : all_floors) {
    Box extent;
    for (std::size_t k = 0; k < map.size(); ++k) {
      if (floor.Holds(map.ap(k))) extent.Add(map.ap(k).x_m, map.ap(k).y_m);
    }
    extent.Grow(settings_.margin_m);
    w.extents.emplace_back(floor, extent);
  }
}

ScanLocator::~ScanLocator() = default;
ScanLocator::ScanLocator(ScanLocator&&) noexcept = default;

Fix ScanLocator::Locate(const Scan& scan) {
  const ApMap& map = map_;
  const ScanSettings& settings = settings_;
  Workspace& w = *work_;
  Fix fix;
  // One reading per map AP (the strongest, should a scan list a BSSID twice).
  std::vector<Reading>& readings = w.readings;
  readings.clear();
  for (const WifiObservation& o : scan.observations) {
    if (!std::isfinite(o.rssi_dbm) || o.rssi_dbm >= 0.0) continue;
    const auto index = map.Find(o.bssid);
    if (!index) continue;
    std::size_t& slot = w.reading_of_ap[*index];
    if (slot == Workspace::kNoReading) {
      slot = readings.size();
      readings.push_back({*index, o.rssi_dbm, std::isfinite(o.age_s) ? o.age_s : 0.0});
    } else if (o.rssi_dbm > readings[slot].rssi_dbm) {
      readings[slot] = {*index, o.rssi_dbm, std::isfinite(o.age_s) ? o.age_s : 0.0};
    }
  }
  for (const Reading& r : readings) w.reading_of_ap[r.ap] = Workspace::kNoReading;
  if (readings.empty()) {
    fix.flags |= kFixNoMapAps;
    return fix;
  }
  // Strongest first (ties: map order, so the result does not depend on the scan's row order).
  std::sort(readings.begin(), readings.end(), [](const Reading& a, const Reading& b) {
    return a.rssi_dbm != b.rssi_dbm ? a.rssi_dbm > b.rssi_dbm : a.ap < b.ap;
  });
  std::vector<char>& site_heard = w.site_heard;
  std::vector<int>& heard_per_site = w.heard_per_site;
  std::fill(site_heard.begin(), site_heard.end(), 0);
  std::fill(heard_per_site.begin(), heard_per_site.end(), 0);
  std::size_t used_sites = 0, keep = 0;
  for (const Reading& r : readings) {
    const std::size_t site = map.ap(r.ap).site;
    if (!site_heard[site]) {
      ++fix.sites;
      site_heard[site] = 1;
      if (used_sites < settings.max_heard_sites) ++used_sites, heard_per_site[site] = -1;
    }
    if (heard_per_site[site] != 0) {  // a used site: all its BSSIDs are used
      heard_per_site[site] = heard_per_site[site] < 0 ? 1 : heard_per_site[site] + 1;
      readings[keep++] = r;
    }
  }
  readings.resize(keep);
  fix.used = readings.size();
  if (fix.sites == 1) fix.flags |= kFixSingleAp;

  std::vector<Floor>& floors = w.floors;
  floors.clear();
  for (const Reading& r : readings) {
    const ResolvedAp& a = map.ap(r.ap);
    if (a.has_floor && std::none_of(floors.begin(), floors.end(),
                                    [&](const Floor& f) { return f.number == a.floor; })) {
      floors.push_back({true, a.floor});
    }
  }
  if (floors.empty()) floors.push_back({});
  if (map.floors().empty()) fix.flags |= kFixUnknownFloor;

  // Each candidate floor searched in turn; the leaves of the best so far kept in best_leaves.
  double best_evidence = -std::numeric_limits<double>::infinity(), norm = 0.0;
  std::size_t best = 0, best_unheard = 0;
  for (std::size_t f = 0; f < floors.size(); ++f) {
    const Floor& floor = floors[f];
    FloorProblem& p = w.problem;
    p.floor = floor;
    p.box = Box{};
    p.heard.clear();
    p.unheard.clear();
    for (const Reading& r : readings) {
      const ResolvedAp& a = map.ap(r.ap);
      RingTerm t = MakeTerm(a, floor, settings.likelihood, r.age_s);
      t.rssi_dbm = r.rssi_dbm;
      t.weight = 1.0 / heard_per_site[a.site];
      p.heard.push_back(t);
      if (floor.Holds(a)) p.box.Add(a.x_m, a.y_m);
    }
    p.box.Grow(settings.margin_m);
    p.prior_area_m2 = std::max(w.ExtentOf(floor).area(), p.box.area());
    if (settings.negative_information) w.UnheardTerms(map, settings);
    w.Search(settings);
    const double z = LogEvidence(w.leaves, p.prior_area_m2);
    // Σ exp(z_f − z_best) accumulated with a running maximum (rescaled when it changes).
    if (f == 0 || z > best_evidence) {
      norm = (f == 0 ? 0.0 : norm * std::exp(best_evidence - z)) + 1.0;
      best_evidence = z;
      best = f;
      best_unheard = p.unheard.size();
      w.best_leaves.swap(w.leaves);
    } else {
      norm += std::exp(z - best_evidence);
    }
  }
  fix.floor_probability = 1.0 / norm;
  if (fix.floor_probability < settings.ambiguous_floor_probability) {
    fix.flags |= kFixFloorAmbiguous;
  }
  fix.floor = floors[best].number;
  fix.has_floor = floors[best].known;
  fix.unheard = best_unheard;
  w.Summarise(fix);
  fix.posterior_r95_m = fix.r95_m;
  fix.map_sigma_m = CommonMapSigma(map, readings, heard_per_site, floors[best], settings, fix);
  const Misfit misfit = ScanMisfit(map, readings, heard_per_site, floors[best], settings, fix);
  fix.reduced_chi2 = misfit.chi2 / misfit.dof;
  if (misfit.chi2 > ChiSquareQuantile99(misfit.dof)) fix.flags |= kFixMapMisfit;
  const double r_discrepancy_m =
      kR95PerSigma *
      std::hypot(settings.discrepancy_sigma_m, settings.map_error_common ? fix.map_sigma_m : 0.0);
  fix.r95_m = std::hypot(fix.r95_m, r_discrepancy_m);
  if (settings.scale_by_misfit) fix.r95_m *= std::sqrt(std::max(1.0, fix.reduced_chi2));
  fix.ok = true;
  return fix;
}

Fix LocateScan(const ApMap& map, const Scan& scan, const ScanSettings& settings) {
  return ScanLocator(map, settings).Locate(scan);
}

std::string FixFlagNames(std::uint32_t flags) {
  static constexpr std::pair<std::uint32_t, const char*> kNames[] = {
      {kFixNoMapAps, "no_map_aps"},
      {kFixSingleAp, "single_ap"},
      {kFixFloorAmbiguous, "floor_ambiguous"},
      {kFixUnknownFloor, "unknown_floor"},
      {kFixMapMisfit, "map_misfit"}};
  std::string out;
  for (const auto& [bit, name] : kNames) {
    if ((flags & bit) == 0) continue;
    if (!out.empty()) out += '|';
    out += name;
  }
  return out;
}

}  // namespace apmap::position
