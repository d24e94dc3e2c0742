#include "apmap/position/scan_locator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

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

// Everything one floor's search needs.
struct FloorProblem {
  Floor floor;
  Box box;
  double prior_area_m2 = 1.0;
  std::vector<RingTerm> heard, unheard;
};

// Unheard sites whose loudest BSSID could reach the box above the threshold (μ + 2σ at the
// box's nearest point), the loudest first, at most max_unheard_sites.
std::vector<RingTerm> UnheardTerms(const ApMap& map, const std::vector<char>& site_heard,
                                   const FloorProblem& p, const ScanSettings& s) {
  const LikelihoodSettings& ls = s.likelihood;
  std::vector<std::pair<double, RingTerm>> candidates;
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
  std::vector<RingTerm> out;
  out.reserve(keep);
  for (std::size_t k = 0; k < keep; ++k) out.push_back(candidates[k].second);
  return out;
}

double CellLogLikelihood(const FloorProblem& p, const ScanSettings& s, double x, double y) {
  const LikelihoodSettings& ls = s.likelihood;
  const double log_inlier = std::log1p(-ls.outlier_fraction);
  const double log_outlier = std::log(ls.outlier_fraction / ls.rssi_span_db);
  double ll = 0.0;
  for (const RingTerm& t : p.heard) ll += HeardLogLikelihood(t, x, y, log_inlier, log_outlier);
  for (const RingTerm& t : p.unheard) {
    ll += MissLogLikelihood(t, x, y, ls.detection_threshold_dbm, ls.miss_probability);
  }
  return ll;
}

// Coarse grid, then the keep_cells best cells split 4 × 4 per level down to res_m; returns the
// leaves (they tile the box).
std::vector<Cell> Search(const FloorProblem& p, const ScanSettings& s) {
  double size_m = s.coarse_m;
  const double w = p.box.x1 - p.box.x0, h = p.box.y1 - p.box.y0;
  while ((std::ceil(w / size_m)) * (std::ceil(h / size_m)) >
         static_cast<double>(s.max_coarse_cells)) {
    size_m *= 1.25;
  }
  const int nx = std::max(1, static_cast<int>(std::ceil(w / size_m)));
  const int ny = std::max(1, static_cast<int>(std::ceil(h / size_m)));
  std::vector<Cell> level;
  level.reserve(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double x = p.box.x0 + (i + 0.5) * size_m, y = p.box.y0 + (j + 0.5) * size_m;
      level.push_back({x, y, size_m, CellLogLikelihood(p, s, x, y)});
    }
  }
  std::vector<Cell> leaves;
  const auto by_ll = [](const Cell& a, const Cell& b) { return a.ll > b.ll; };
  while (size_m > s.res_m * (1.0 + 1e-9)) {
    const std::size_t keep = std::min(level.size(), s.keep_cells);
    std::partial_sort(level.begin(), level.begin() + static_cast<std::ptrdiff_t>(keep), level.end(),
                      by_ll);
    leaves.insert(leaves.end(), level.begin() + static_cast<std::ptrdiff_t>(keep), level.end());
    std::vector<Cell> next;
    next.reserve(keep * 16);
    const double child_m = size_m / 4.0;
    for (std::size_t k = 0; k < keep; ++k) {
      const Cell& c = level[k];
      for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
          const double x = c.x_m + (i - 1.5) * child_m, y = c.y_m + (j - 1.5) * child_m;
          next.push_back({x, y, child_m, CellLogLikelihood(p, s, x, y)});
        }
      }
    }
    level = std::move(next);
    size_m = child_m;
  }
  leaves.insert(leaves.end(), level.begin(), level.end());
  return leaves;
}

double LogEvidence(const std::vector<Cell>& leaves, double prior_area_m2) {
  double max_ll = -std::numeric_limits<double>::infinity();
  for (const Cell& c : leaves) max_ll = std::max(max_ll, c.ll);
  double sum = 0.0;
  for (const Cell& c : leaves) sum += std::exp(c.ll - max_ll) * c.size_m * c.size_m;
  return max_ll + std::log(sum) - std::log(prior_area_m2);
}

// Posterior mean, HPD area and the 95 % quantile of the distance from the mean.
void Summarise(std::vector<Cell> leaves, Fix& fix) {
  double max_ll = -std::numeric_limits<double>::infinity();
  for (const Cell& c : leaves) max_ll = std::max(max_ll, c.ll);
  std::vector<double> mass(leaves.size());
  double total = 0.0, mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < leaves.size(); ++k) {
    const Cell& c = leaves[k];
    mass[k] = std::exp(c.ll - max_ll) * c.size_m * c.size_m;
    total += mass[k];
    mx += mass[k] * c.x_m;
    my += mass[k] * c.y_m;
  }
  fix.x_m = mx / total;
  fix.y_m = my / total;

  std::vector<std::size_t> order(leaves.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return leaves[a].ll > leaves[b].ll; });
  double acc = 0.0, area = 0.0;
  for (std::size_t k : order) {
    if (acc >= 0.95 * total) break;
    acc += mass[k];
    area += leaves[k].size_m * leaves[k].size_m;
  }
  fix.area95_m2 = area;

  std::vector<double> dist(leaves.size());
  for (std::size_t k = 0; k < leaves.size(); ++k) {
    dist[k] = std::hypot(leaves[k].x_m - fix.x_m, leaves[k].y_m - fix.y_m);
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

}  // namespace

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

Fix LocateScan(const ApMap& map, const Scan& scan, const ScanSettings& settings) {
  Validate(settings);
  Fix fix;
  // One reading per map AP (the strongest, should a scan list a BSSID twice).
  std::vector<Reading> readings;
  for (const WifiObservation& o : scan.observations) {
    if (!std::isfinite(o.rssi_dbm) || o.rssi_dbm >= 0.0) continue;
    const auto index = map.Find(o.bssid);
    if (!index) continue;
    auto same = std::find_if(readings.begin(), readings.end(),
                             [&](const Reading& r) { return r.ap == *index; });
    if (same == readings.end()) {
      readings.push_back({*index, o.rssi_dbm, std::isfinite(o.age_s) ? o.age_s : 0.0});
    } else if (o.rssi_dbm > same->rssi_dbm) {
      *same = {*index, o.rssi_dbm, std::isfinite(o.age_s) ? o.age_s : 0.0};
    }
  }
  if (readings.empty()) {
    fix.flags |= kFixNoMapAps;
    return fix;
  }
  // Strongest first (ties: map order, so the result does not depend on the scan's row order).
  std::sort(readings.begin(), readings.end(), [](const Reading& a, const Reading& b) {
    return a.rssi_dbm != b.rssi_dbm ? a.rssi_dbm > b.rssi_dbm : a.ap < b.ap;
  });
  std::vector<char> site_heard(map.site_count(), 0);
  std::vector<int> heard_per_site(map.site_count(), 0);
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

  std::vector<Floor> floors;
  for (const Reading& r : readings) {
    const ResolvedAp& a = map.ap(r.ap);
    if (a.has_floor && std::none_of(floors.begin(), floors.end(),
                                    [&](const Floor& f) { return f.number == a.floor; })) {
      floors.push_back({true, a.floor});
    }
  }
  if (floors.empty()) floors.push_back({});
  if (map.floors().empty()) fix.flags |= kFixUnknownFloor;

  std::vector<double> evidence;
  std::vector<std::vector<Cell>> leaves;
  std::vector<std::size_t> unheard_counts;
  for (const Floor& floor : floors) {
    FloorProblem p;
    p.floor = floor;
    for (const Reading& r : readings) {
      const ResolvedAp& a = map.ap(r.ap);
      RingTerm t = MakeTerm(a, floor, settings.likelihood, r.age_s);
      t.rssi_dbm = r.rssi_dbm;
      t.weight = 1.0 / heard_per_site[a.site];
      p.heard.push_back(t);
      if (floor.Holds(a)) p.box.Add(a.x_m, a.y_m);
    }
    p.box.Grow(settings.margin_m);
    Box extent;
    for (std::size_t k = 0; k < map.size(); ++k) {
      if (floor.Holds(map.ap(k))) extent.Add(map.ap(k).x_m, map.ap(k).y_m);
    }
    extent.Grow(settings.margin_m);
    p.prior_area_m2 = std::max(extent.area(), p.box.area());
    if (settings.negative_information) p.unheard = UnheardTerms(map, site_heard, p, settings);
    leaves.push_back(Search(p, settings));
    evidence.push_back(LogEvidence(leaves.back(), p.prior_area_m2));
    unheard_counts.push_back(p.unheard.size());
  }
  const std::size_t best = static_cast<std::size_t>(
      std::max_element(evidence.begin(), evidence.end()) - evidence.begin());
  double norm = 0.0;
  for (double z : evidence) norm += std::exp(z - evidence[best]);
  fix.floor_probability = 1.0 / norm;
  if (fix.floor_probability < settings.ambiguous_floor_probability) {
    fix.flags |= kFixFloorAmbiguous;
  }
  fix.floor = floors[best].number;
  fix.has_floor = floors[best].known;
  fix.unheard = unheard_counts[best];
  Summarise(std::move(leaves[best]), fix);
  const double r_discrepancy_m = kR95PerSigma * settings.discrepancy_sigma_m;
  fix.r95_m = std::hypot(fix.r95_m, r_discrepancy_m);
  fix.ok = true;
  return fix;
}

std::string FixFlagNames(std::uint32_t flags) {
  static constexpr std::pair<std::uint32_t, const char*> kNames[] = {
      {kFixNoMapAps, "no_map_aps"},
      {kFixSingleAp, "single_ap"},
      {kFixFloorAmbiguous, "floor_ambiguous"},
      {kFixUnknownFloor, "unknown_floor"}};
  std::string out;
  for (const auto& [bit, name] : kNames) {
    if ((flags & bit) == 0) continue;
    if (!out.empty()) out += '|';
    out += name;
  }
  return out;
}

}  // namespace apmap::position
