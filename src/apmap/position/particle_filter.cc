#include "apmap/position/particle_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace apmap::position {
namespace {

double LogMeanExp(const std::vector<double>& v) {
  const double top = *std::max_element(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += std::exp(x - top);
  return top + std::log(sum / static_cast<double>(v.size()));
}

constexpr double kPi = 3.14159265358979323846;
constexpr double kR95PerSigma = 2.4477468306808161;  // 2-D Gaussian: √(−2 ln 0.05)

double WrapAngle(double a) {
  if (a > kPi || a <= -kPi) a = std::remainder(a, 2.0 * kPi);
  return a;
}

// The locator's fixes place the initial cloud and the relocalisation candidates (proposals
// the weights correct); their spread is the posterior's. The misfit scale (scan_locator.h) is
// for a single fix's reported radius: with it the proposals grew wider where the scan fits
// the map worst, and the unknown-start error on the MS ILC walks rose from 14.94 / 15.28 /
// 14.98 m to 15.29 / 15.92 / 15.83 m (seeds 1–3, walls, docs/position.md).
ScanSettings ProposalSettings(ScanSettings scan) {
  scan.scale_by_misfit = false;
  return scan;
}

}  // namespace

void ParticleFilterSettings::Validate() const {
  const auto nonneg = [](double v) { return v >= 0.0 && std::isfinite(v); };
  const bool ok = particles >= 1 && particles <= 1000000 && nonneg(step_length_sigma) &&
                  nonneg(step_heading_sigma_rad) && nonneg(heading_drift_sigma_rad) &&
                  nonneg(scale_drift_sigma) && scale_min > 0.0 && scale_min <= 1.0 &&
                  scale_max >= 1.0 && std::isfinite(scale_max) && floor_change_probability >= 0.0 &&
                  floor_change_probability <= 1.0 && wall_crossing_weight > 0.0 &&
                  wall_crossing_weight <= 1.0 && nonneg(start_position_sigma_m) &&
                  nonneg(start_heading_sigma_rad) && nonneg(start_scale_sigma) &&
                  global_r95_factor >= 1.0 && std::isfinite(global_r95_factor) &&
                  global_min_sigma_m > 0.0 && std::isfinite(global_min_sigma_m) &&
                  scan_exponent > 0.0 && scan_exponent <= 1.0 && resample_fraction > 0.0 &&
                  resample_fraction <= 1.0 && relocalisation_probability >= 0.0 &&
                  relocalisation_probability < 1.0 && relocalisation_fraction > 0.0 &&
                  relocalisation_fraction <= 1.0 && nonneg(map_error_length_m);
  if (!ok) {
    throw std::invalid_argument(
        "ParticleFilterSettings: need 1 <= particles <= 10^6, finite noise sigmas >= 0, "
        "0 < scale_min <= 1 <= scale_max, floor_change_probability in [0, 1], "
        "wall_crossing_weight in (0, 1], global_r95_factor >= 1, global_min_sigma_m > 0, "
        "scan_exponent in (0, 1], resample_fraction in (0, 1], relocalisation_probability in "
        "[0, 1), relocalisation_fraction in (0, 1]");
  }
  position::Validate(scan);
}

ParticleFilter::ParticleFilter(const ApMap& map, const ParticleFilterSettings& settings,
                               const WallMap* walls)
    : map_(map),
      settings_(settings),
      walls_(walls),
      rng_(settings.seed),
      model_(settings.scan.likelihood),
      batch_(model_),
      locator_(map, ProposalSettings(settings.scan)) {
  settings_.Validate();
  map_floors_ = map.floors();
  const std::size_t n = settings_.particles;
  const std::size_t floors = std::max<std::size_t>(1, map_floors_.size());
  for (auto* v : {&x_, &y_, &offset_, &scale_, &log_w_, &tmp_x_, &tmp_y_, &tmp_offset_, &tmp_scale_,
                  &weight_, &map_ex_, &map_ey_, &tmp_map_ex_, &tmp_map_ey_}) {
    v->assign(n, 0.0);
  }
  floor_.assign(n, 0);
  tmp_floor_.assign(n, 0);
  scan_log_l_.assign(n, 0.0);
  const auto m = static_cast<std::size_t>(
      std::ceil(settings_.relocalisation_fraction * static_cast<double>(n)));
  for (auto* v : {&cand_x_, &cand_y_, &cand_log_v_, &cand_ex_, &cand_ey_}) v->assign(m, 0.0);
  const std::size_t both = std::max(n, m);
  for (auto* v : {&eval_x_, &eval_y_, &eval_ll_, &gather_x_, &gather_y_, &gather_ll_}) {
    v->assign(both, 0.0);
  }
  eval_floor_.assign(both, 0);
  gather_index_.assign(both, 0);
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (std::size_t k = 0; k < map.size(); ++k) {
    x0 = std::min(x0, map.ap(k).x_m), x1 = std::max(x1, map.ap(k).x_m);
    y0 = std::min(y0, map.ap(k).y_m), y1 = std::max(y1, map.ap(k).y_m);
  }
  const double margin_m = settings_.scan.margin_m;
  if (map.size() > 0) prior_area_m2_ = (x1 - x0 + 2.0 * margin_m) * (y1 - y0 + 2.0 * margin_m);
  distance_weight_.reserve(n);
  floor_votes_.assign(floors, 0.0);
  readings_.reserve(map.size());
  repeated_aps_.reserve(map.size());
  ap_stamp_.assign(map.size(), 0);
  ap_slot_.assign(map.size(), 0);
  last_sighting_s_.assign(map.size(), -std::numeric_limits<double>::infinity());
  site_stamp_.assign(map.site_count(), 0);
  heard_per_site_.assign(map.site_count(), 0);
  heard_terms_.resize(floors);
  unheard_terms_.resize(floors);
  for (std::size_t f = 0; f < floors; ++f) {
    heard_terms_[f].reserve(map.size());
    unheard_terms_[f].reserve(settings_.scan.max_unheard_sites);
  }
  candidates_.reserve(map.site_count());
  batch_.Reserve(map.size(), settings_.scan.max_unheard_sites);
  StartUnknown();
}

int ParticleFilter::FloorNumber(std::size_t floor_index) const {
  return map_floors_.empty() ? 0 : map_floors_[floor_index];
}

void ParticleFilter::StartKnown(const KnownStart& start) {
  std::uint16_t floor_index = 0;
  for (std::size_t f = 0; f < map_floors_.size(); ++f) {  // the map floor nearest the start's
    if (std::abs(map_floors_[f] - start.floor) < std::abs(map_floors_[floor_index] - start.floor)) {
      floor_index = static_cast<std::uint16_t>(f);
    }
  }
  const ParticleFilterSettings& s = settings_;
  for (std::size_t j = 0; j < x_.size(); ++j) {
    x_[j] = start.x_m + s.start_position_sigma_m * normal_(rng_);
    y_[j] = start.y_m + s.start_position_sigma_m * normal_(rng_);
    offset_[j] = WrapAngle(start.heading_offset_rad + s.start_heading_sigma_rad * normal_(rng_));
    scale_[j] = std::clamp(1.0 + s.start_scale_sigma * normal_(rng_), s.scale_min, s.scale_max);
    floor_[j] = floor_index;
    log_w_[j] = 0.0;
    DrawMapError(j);
  }
  initialised_ = true;
  start_known_ = true;
  walked_since_scan_m_ = 0.0;
  std::fill(last_sighting_s_.begin(), last_sighting_s_.end(),
            -std::numeric_limits<double>::infinity());
  estimate_ = FilterEstimate{};
  ComputeEstimate();
}

void ParticleFilter::StartUnknown(bool heading_known) {
  initialised_ = false;
  start_known_ = false;
  unknown_heading_known_ = heading_known;
  std::fill(last_sighting_s_.begin(), last_sighting_s_.end(),
            -std::numeric_limits<double>::infinity());
  estimate_ = FilterEstimate{};
}

void ParticleFilter::BlurredPositions(const std::vector<double>& x, const std::vector<double>& y,
                                      const std::vector<double>& ex, const std::vector<double>& ey,
                                      std::size_t count, const Fix& fix) {
  const ParticleFilterSettings& s = settings_;
  const bool blur = s.map_blur && fix.ok;
  const double shared_m = blur ? fix.map_sigma_m : 0.0;
  const double local_m = blur ? s.scan.discrepancy_sigma_m : 0.0;
  if (!(s.map_error_length_m > 0.0)) {  // one fresh draw of both parts per scan
    const double blur_m = std::hypot(local_m, shared_m);
    for (std::size_t j = 0; j < count; ++j) {
      eval_x_[j] = x[j] + (blur_m > 0.0 ? blur_m * normal_(rng_) : 0.0);
      eval_y_[j] = y[j] + (blur_m > 0.0 ? blur_m * normal_(rng_) : 0.0);
    }
    return;
  }
  for (std::size_t j = 0; j < count; ++j) {
    eval_x_[j] = x[j] + shared_m * ex[j] + (local_m > 0.0 ? local_m * normal_(rng_) : 0.0);
    eval_y_[j] = y[j] + shared_m * ey[j] + (local_m > 0.0 ? local_m * normal_(rng_) : 0.0);
  }
}

void ParticleFilter::AdvanceMapError() {
  const double length_m = settings_.map_error_length_m;
  const double walked_m = walked_since_scan_m_;
  walked_since_scan_m_ = 0.0;
  if (!(length_m > 0.0) || !(walked_m > 0.0)) return;
  // The AR(1) of every step since the last scan at once: ρ = Π exp(−l_k / L) = exp(−Σ l_k / L).
  const double rho = std::exp(-walked_m / length_m);
  const double innovation = std::sqrt(1.0 - rho * rho);
  for (std::size_t j = 0; j < x_.size(); ++j) {
    map_ex_[j] = rho * map_ex_[j] + innovation * normal_(rng_);
    map_ey_[j] = rho * map_ey_[j] + innovation * normal_(rng_);
  }
}

void ParticleFilter::DrawMapError(std::size_t j) {
  if (!(settings_.map_error_length_m > 0.0)) return;  // a fresh draw per scan instead
  map_ex_[j] = normal_(rng_);
  map_ey_[j] = normal_(rng_);
}

void ParticleFilter::Predict(const PdrStep& step) {
  ++estimate_.steps;
  estimate_.t_s = step.t_s;
  if (!initialised_) return;
  const ParticleFilterSettings& s = settings_;
  const bool moves = std::isfinite(step.length_m) && step.length_m > 0.0 &&
                     std::isfinite(step.heading_rad) && step.length_m < 1e3;
  const double length_m = moves ? step.length_m : 0.0;
  const double heading_rad = moves ? step.heading_rad : 0.0;
  const double log_wall = std::log(s.wall_crossing_weight);
  const auto last_floor = static_cast<std::uint16_t>(floor_votes_.size() - 1);
  bool hit = false;
  walked_since_scan_m_ += length_m;
  for (std::size_t j = 0; j < x_.size(); ++j) {
    offset_[j] = WrapAngle(offset_[j] + s.heading_drift_sigma_rad * normal_(rng_));
    scale_[j] =
        std::clamp(scale_[j] + s.scale_drift_sigma * normal_(rng_), s.scale_min, s.scale_max);
    const double l =
        std::max(0.0, length_m * scale_[j] * (1.0 + s.step_length_sigma * normal_(rng_)));
    const double a = heading_rad + offset_[j] + s.step_heading_sigma_rad * normal_(rng_);
    const double nx = x_[j] - l * std::sin(a), ny = y_[j] + l * std::cos(a);
    if (walls_ != nullptr && l > 0.0 && walls_->Crosses(x_[j], y_[j], nx, ny)) {
      log_w_[j] += log_wall;
      hit = true;
    }
    x_[j] = nx;
    y_[j] = ny;
    if (s.floor_change_probability > 0.0 && last_floor > 0 &&
        uniform_(rng_) < s.floor_change_probability) {
      const bool up = uniform_(rng_) < 0.5;
      if (up && floor_[j] < last_floor) ++floor_[j];
      if (!up && floor_[j] > 0) --floor_[j];
    }
  }
  if (hit) NormaliseAndMaybeResample();
  ComputeEstimate();
}

bool ParticleFilter::SelectReadings(const Scan& scan) {
  ++stamp_;
  readings_.clear();
  for (const WifiObservation& o : scan.observations) {
    if (!std::isfinite(o.rssi_dbm) || o.rssi_dbm >= 0.0) continue;
    const auto index = map_.Find(o.bssid);
    if (!index) continue;
    const double age_s = std::isfinite(o.age_s) ? o.age_s : 0.0;
    if (ap_stamp_[*index] != stamp_) {  // one reading per AP: the strongest
      ap_stamp_[*index] = stamp_;
      ap_slot_[*index] = readings_.size();
      readings_.push_back({*index, o.rssi_dbm, age_s});
    } else if (o.rssi_dbm > readings_[ap_slot_[*index]].rssi_dbm) {
      readings_[ap_slot_[*index]] = {*index, o.rssi_dbm, age_s};
    }
  }
  // Cached repeats of a sighting already used: heard (no negative information), not reused.
  // 1 ms: the logs' time resolution.
  std::size_t fresh = 0;
  repeated_aps_.clear();
  for (std::size_t k = 0; k < readings_.size(); ++k) {
    const Reading r = readings_[k];
    const double sighting_s = scan.t_s - r.age_s;
    if (std::abs(sighting_s - last_sighting_s_[r.ap]) < 1e-3) {
      repeated_aps_.push_back(r.ap);
      continue;
    }
    last_sighting_s_[r.ap] = sighting_s;
    readings_[fresh++] = r;
  }
  readings_.resize(fresh);
  if (readings_.empty()) return false;
  // As LocateScan: strongest first (ties: map order), the max_heard_sites strongest sites with
  // all their BSSIDs; every heard site counts as heard (never as negative information).
  std::sort(readings_.begin(), readings_.end(), [](const Reading& a, const Reading& b) {
    return a.rssi_dbm != b.rssi_dbm ? a.rssi_dbm > b.rssi_dbm : a.ap < b.ap;
  });
  std::size_t used_sites = 0, keep = 0;
  for (std::size_t k = 0; k < readings_.size(); ++k) {
    const Reading r = readings_[k];
    const std::size_t site = map_.ap(r.ap).site;
    if (site_stamp_[site] != stamp_) {
      site_stamp_[site] = stamp_;
      heard_per_site_[site] = 0;
      if (used_sites < settings_.scan.max_heard_sites) ++used_sites, heard_per_site_[site] = -1;
    }
    if (heard_per_site_[site] != 0) {
      heard_per_site_[site] = heard_per_site_[site] < 0 ? 1 : heard_per_site_[site] + 1;
      readings_[keep++] = r;
    }
  }
  readings_.resize(keep);
  for (std::size_t ap : repeated_aps_) {
    const std::size_t site = map_.ap(ap).site;
    if (site_stamp_[site] != stamp_) site_stamp_[site] = stamp_, heard_per_site_[site] = 0;
  }
  return true;
}

void ParticleFilter::BuildTerms(double box_x0, double box_y0, double box_x1, double box_y1) {
  const LikelihoodSettings& ls = settings_.scan.likelihood;
  const auto box_distance = [&](double x, double y) {
    const double dx = std::max({box_x0 - x, 0.0, x - box_x1});
    const double dy = std::max({box_y0 - y, 0.0, y - box_y1});
    return std::hypot(dx, dy);
  };
  for (std::size_t f = 0; f < heard_terms_.size(); ++f) {
    const bool known = !map_floors_.empty();
    const int number = FloorNumber(f);
    const auto separation = [&](const ResolvedAp& a) {
      return known && a.has_floor ? std::abs(a.floor - number) : 0;
    };
    std::vector<RingTerm>& heard = heard_terms_[f];
    heard.clear();
    for (const Reading& r : readings_) {
      const ResolvedAp& a = map_.ap(r.ap);
      RingTerm t = MakeRingTerm(a, separation(a), ls, r.age_s);
      t.rssi_dbm = r.rssi_dbm;
      t.weight = 1.0 / heard_per_site_[a.site];
      heard.push_back(t);
    }
    std::vector<RingTerm>& unheard = unheard_terms_[f];
    unheard.clear();
    if (!settings_.scan.negative_information) continue;
    // As LocateScan: unheard sites whose loudest BSSID could reach the cloud's box above the
    // threshold (μ + 2σ at the box's nearest point), the loudest first.
    candidates_.clear();
    for (std::size_t site = 0; site < map_.site_count(); ++site) {
      if (site_stamp_[site] == stamp_) continue;
      RingTerm best;
      double best_mu = -std::numeric_limits<double>::infinity();
      for (std::size_t member : map_.site_members(site)) {
        const ResolvedAp& a = map_.ap(member);
        const RingTerm t = MakeRingTerm(a, separation(a), ls, 0.0);
        const double d_m = box_distance(t.x_m, t.y_m);
        double mu = 0.0, var = 0.0;
        RingMeanAndVariance(t, t.x_m + d_m, t.y_m, mu, var);
        mu += 2.0 * std::sqrt(var);
        if (mu > best_mu) best_mu = mu, best = t;
      }
      if (best_mu > ls.detection_threshold_dbm) candidates_.emplace_back(best_mu, best);
    }
    const std::size_t keep = std::min(candidates_.size(), settings_.scan.max_unheard_sites);
    std::partial_sort(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(keep),
                      candidates_.end(),
                      [](const auto& a, const auto& b) { return a.first > b.first; });
    for (std::size_t k = 0; k < keep; ++k) unheard.push_back(candidates_[k].second);
  }
}

void ParticleFilter::LogLikelihoods(std::span<const std::uint16_t> floors, std::size_t count,
                                    std::span<double> out) {
  const std::span<const double> xs(eval_x_.data(), count), ys(eval_y_.data(), count);
  if (heard_terms_.size() == 1) {  // one floor: every position at once
    batch_.SetTerms(heard_terms_[0], unheard_terms_[0]);
    batch_.Evaluate(xs, ys, out.first(count));
    return;
  }
  for (std::size_t f = 0; f < heard_terms_.size(); ++f) {  // gather each floor's positions
    std::size_t n = 0;
    for (std::size_t j = 0; j < count; ++j) {
      if (floors[j] != f) continue;
      gather_x_[n] = xs[j], gather_y_[n] = ys[j], gather_index_[n] = j;
      ++n;
    }
    if (n == 0) continue;
    batch_.SetTerms(heard_terms_[f], unheard_terms_[f]);
    batch_.Evaluate(std::span<const double>(gather_x_.data(), n),
                    std::span<const double>(gather_y_.data(), n),
                    std::span<double>(gather_ll_.data(), n));
    for (std::size_t k = 0; k < n; ++k) out[gather_index_[k]] = gather_ll_[k];
  }
}

bool ParticleFilter::Update(const Scan& scan) {
  estimate_.t_s = std::max(estimate_.t_s, scan.t_s);
  if (!SelectReadings(scan)) return false;
  if (!initialised_) return InitialiseFromScan(scan);
  const ParticleFilterSettings& s = settings_;
  const bool relocalise = !start_known_ && s.relocalisation_probability > 0.0;
  Fix fix;
  if (s.map_blur || relocalise) fix = locator_.Locate(scan);
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (std::size_t j = 0; j < x_.size(); ++j) {
    x0 = std::min(x0, x_[j]);
    x1 = std::max(x1, x_[j]);
    y0 = std::min(y0, y_[j]);
    y1 = std::max(y1, y_[j]);
  }
  const double sigma_g = GlobalSigma(fix);
  if (relocalise && fix.ok) {  // the candidates' box too: one set of terms for both hypotheses
    x0 = std::min(x0, fix.x_m - 3.0 * sigma_g), x1 = std::max(x1, fix.x_m + 3.0 * sigma_g);
    y0 = std::min(y0, fix.y_m - 3.0 * sigma_g), y1 = std::max(y1, fix.y_m + 3.0 * sigma_g);
  }
  BuildTerms(x0, y0, x1, y1);
  const double beta = s.scan_exponent;
  if (s.map_blur && fix.ok) {
    estimate_.map_blur_m = std::hypot(s.scan.discrepancy_sigma_m, fix.map_sigma_m);
  }
  AdvanceMapError();
  BlurredPositions(x_, y_, map_ex_, map_ey_, x_.size(), fix);
  LogLikelihoods(floor_, x_.size(), scan_log_l_);
  for (double& l : scan_log_l_) l *= beta;
  ++estimate_.scans;
  estimate_.lost_probability = 0.0;
  if (!(relocalise && fix.ok && Relocalise(fix))) {
    for (std::size_t j = 0; j < x_.size(); ++j) log_w_[j] += scan_log_l_[j];
    NormaliseAndMaybeResample();
  }
  ComputeEstimate();
  return true;
}

double ParticleFilter::GlobalSigma(const Fix& fix) const {
  return std::max(settings_.global_min_sigma_m,
                  settings_.global_r95_factor * fix.r95_m / kR95PerSigma);
}

bool ParticleFilter::Relocalise(const Fix& fix) {
  const ParticleFilterSettings& s = settings_;
  const double sigma_g = GlobalSigma(fix);
  const std::size_t floor_index = FloorIndexOf(fix);
  // log p_u: importance sampling of (1/A) ∫ L^β; 1/q = 2π σ_g² exp(|u|²/2).
  const double log_q_norm = std::log(2.0 * kPi * sigma_g * sigma_g);
  const std::size_t m = cand_x_.size();
  for (std::size_t i = 0; i < m; ++i) {
    const double ux = normal_(rng_), uy = normal_(rng_);
    cand_x_[i] = fix.x_m + sigma_g * ux;
    cand_y_[i] = fix.y_m + sigma_g * uy;
    eval_floor_[i] = static_cast<std::uint16_t>(floor_index);
    cand_log_v_[i] = 0.5 * (ux * ux + uy * uy) + log_q_norm;
    cand_ex_[i] = normal_(rng_);  // the map's error there, from its prior
    cand_ey_[i] = normal_(rng_);
  }
  BlurredPositions(cand_x_, cand_y_, cand_ex_, cand_ey_, m, fix);
  LogLikelihoods(eval_floor_, m, eval_ll_);
  for (std::size_t i = 0; i < m; ++i) cand_log_v_[i] += s.scan_exponent * eval_ll_[i];
  const double log_pu = LogMeanExp(cand_log_v_) - std::log(prior_area_m2_);
  // log p_c = log Σ_j w_j L_j^β with w_j the normalised weights.
  double max_c = -std::numeric_limits<double>::infinity(), max_w = max_c;
  for (std::size_t j = 0; j < x_.size(); ++j) {
    max_c = std::max(max_c, log_w_[j] + scan_log_l_[j]);
    max_w = std::max(max_w, log_w_[j]);
  }
  double sum_c = 0.0, sum_w = 0.0;
  for (std::size_t j = 0; j < x_.size(); ++j) {
    sum_c += std::exp(log_w_[j] + scan_log_l_[j] - max_c);
    sum_w += std::exp(log_w_[j] - max_w);
  }
  const double log_pc = max_c + std::log(sum_c) - max_w - std::log(sum_w);
  const double eps = s.relocalisation_probability;
  // P = 1 / (1 + (1 − ε) p_c / (ε p_u)).
  const double lost = 1.0 / (1.0 + std::exp(std::log1p(-eps) + log_pc - std::log(eps) - log_pu));
  estimate_.lost_probability = lost;
  const auto n = static_cast<double>(x_.size());
  if (!(lost * n >= 1.0)) return false;
  // Weights of the N + M: the cloud's w_j L_j^β / p_c · (1 − P), the candidates' v_i / Σv · P.
  const double max_v = *std::max_element(cand_log_v_.begin(), cand_log_v_.end());
  double sum_v = 0.0;
  for (double lv : cand_log_v_) sum_v += std::exp(lv - max_v);
  for (std::size_t j = 0; j < x_.size(); ++j) {
    weight_[j] = (1.0 - lost) * std::exp(log_w_[j] + scan_log_l_[j] - max_c) / sum_c;
  }
  for (double& lv : cand_log_v_) lv = lost * std::exp(lv - max_v) / sum_v;  // now weights
  if (ResampleWithCandidates(fix)) ++estimate_.relocalisations;
  return true;
}

bool ParticleFilter::ResampleWithCandidates(const Fix& fix) {
  const ParticleFilterSettings& s = settings_;
  const std::size_t n = x_.size(), m = cand_x_.size();
  const auto floor_index = static_cast<std::uint16_t>(FloorIndexOf(fix));
  const double step = 1.0 / static_cast<double>(n);
  double u = step * uniform_(rng_), cumulative = weight_[0];
  std::size_t j = 0;
  const auto weight_of = [&](std::size_t k) { return k < n ? weight_[k] : cand_log_v_[k - n]; };
  bool redrawn = false;
  for (std::size_t k = 0; k < n; ++k) {
    while (u > cumulative && j + 1 < n + m) cumulative += weight_of(++j);
    if (j < n) {
      tmp_x_[k] = x_[j], tmp_y_[k] = y_[j], tmp_offset_[k] = offset_[j];
      tmp_scale_[k] = scale_[j], tmp_floor_[k] = floor_[j];
      tmp_map_ex_[k] = map_ex_[j], tmp_map_ey_[k] = map_ey_[j];
    } else {  // a candidate: heading and scale as at an unknown start
      redrawn = true;
      tmp_x_[k] = cand_x_[j - n], tmp_y_[k] = cand_y_[j - n];
      tmp_map_ex_[k] = cand_ex_[j - n], tmp_map_ey_[k] = cand_ey_[j - n];
      // The frame: the cloud's offset after a known start, 0 with an absolute heading, else
      // unknown.
      const double mean = start_known_ ? estimate_.heading_offset_rad : 0.0;
      tmp_offset_[k] = start_known_ || unknown_heading_known_
                           ? WrapAngle(mean + s.start_heading_sigma_rad * normal_(rng_))
                           : kPi * (1.0 - 2.0 * uniform_(rng_));
      tmp_scale_[k] =
          std::clamp(1.0 + s.start_scale_sigma * normal_(rng_), s.scale_min, s.scale_max);
      tmp_floor_[k] = floor_index;
    }
    u += step;
  }
  AdoptResampled();
  return redrawn;
}

std::size_t ParticleFilter::FloorIndexOf(const Fix& fix) const {
  for (std::size_t f = 0; f < map_floors_.size(); ++f) {
    if (fix.has_floor && map_floors_[f] == fix.floor) return f;
  }
  return 0;
}

bool ParticleFilter::InitialiseFromScan(const Scan& scan) {
  const Fix fix = locator_.Locate(scan);
  if (!fix.ok) return false;
  walked_since_scan_m_ = 0.0;
  // The locator selected its readings the same way; SelectReadings' buffers still hold them.
  const ParticleFilterSettings& s = settings_;
  const double sigma_m = GlobalSigma(fix);
  const auto floor_index = static_cast<std::uint16_t>(FloorIndexOf(fix));
  BuildTerms(fix.x_m - 3.0 * sigma_m, fix.y_m - 3.0 * sigma_m, fix.x_m + 3.0 * sigma_m,
             fix.y_m + 3.0 * sigma_m);
  for (std::size_t j = 0; j < x_.size(); ++j) {
    const double ux = normal_(rng_), uy = normal_(rng_);
    x_[j] = fix.x_m + sigma_m * ux;
    y_[j] = fix.y_m + sigma_m * uy;
    offset_[j] = unknown_heading_known_ ? WrapAngle(s.start_heading_sigma_rad * normal_(rng_))
                                        : kPi * (1.0 - 2.0 * uniform_(rng_));
    scale_[j] = std::clamp(1.0 + s.start_scale_sigma * normal_(rng_), s.scale_min, s.scale_max);
    floor_[j] = floor_index;
    eval_x_[j] = x_[j];
    eval_y_[j] = y_[j];
    log_w_[j] = 0.5 * (ux * ux + uy * uy);  // 1 / q: −log q = (ux² + uy²) / 2 + const
    DrawMapError(j);
  }
  LogLikelihoods(floor_, x_.size(), eval_ll_);
  for (std::size_t j = 0; j < x_.size(); ++j)
    log_w_[j] += s.scan_exponent * eval_ll_[j];  // L^β / q
  initialised_ = true;
  ++estimate_.scans;
  NormaliseAndMaybeResample();
  ComputeEstimate();
  return true;
}

void ParticleFilter::NormaliseAndMaybeResample() {
  double max_lw = -std::numeric_limits<double>::infinity();
  for (double lw : log_w_) max_lw = std::max(max_lw, lw);
  if (!std::isfinite(max_lw)) {  // every weight lost (cannot happen with finite terms): reset
    std::fill(log_w_.begin(), log_w_.end(), 0.0);
    return;
  }
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t j = 0; j < log_w_.size(); ++j) {
    log_w_[j] -= max_lw;
    weight_[j] = std::exp(log_w_[j]);
    sum += weight_[j];
  }
  for (std::size_t j = 0; j < log_w_.size(); ++j) {
    weight_[j] /= sum;
    sum2 += weight_[j] * weight_[j];
  }
  const double n = static_cast<double>(log_w_.size());
  if (1.0 / sum2 < settings_.resample_fraction * n) Resample();
}

void ParticleFilter::Resample() {
  // Systematic: one uniform u0 in [0, 1/N), points u0 + k/N through the cumulative weights.
  const std::size_t n = x_.size();
  const double step = 1.0 / static_cast<double>(n);
  double u = step * uniform_(rng_), cumulative = weight_[0];
  std::size_t j = 0;
  for (std::size_t k = 0; k < n; ++k) {
    while (u > cumulative && j + 1 < n) cumulative += weight_[++j];
    tmp_x_[k] = x_[j];
    tmp_y_[k] = y_[j];
    tmp_offset_[k] = offset_[j];
    tmp_scale_[k] = scale_[j];
    tmp_floor_[k] = floor_[j];
    tmp_map_ex_[k] = map_ex_[j];
    tmp_map_ey_[k] = map_ey_[j];
    u += step;
  }
  AdoptResampled();
}

void ParticleFilter::AdoptResampled() {
  x_.swap(tmp_x_);
  y_.swap(tmp_y_);
  offset_.swap(tmp_offset_);
  scale_.swap(tmp_scale_);
  floor_.swap(tmp_floor_);
  map_ex_.swap(tmp_map_ex_);
  map_ey_.swap(tmp_map_ey_);
  std::fill(log_w_.begin(), log_w_.end(), 0.0);
  ++estimate_.resamples;
}

void ParticleFilter::ComputeEstimate() {
  estimate_.initialised = initialised_;
  if (!initialised_) return;
  double max_lw = -std::numeric_limits<double>::infinity();
  for (double lw : log_w_) max_lw = std::max(max_lw, lw);
  double sum = 0.0;
  for (std::size_t j = 0; j < log_w_.size(); ++j) {
    weight_[j] = std::exp(log_w_[j] - max_lw);
    sum += weight_[j];
  }
  double mx = 0.0, my = 0.0, ms = 0.0, sin_sum = 0.0, cos_sum = 0.0, sum2 = 0.0;
  std::fill(floor_votes_.begin(), floor_votes_.end(), 0.0);
  for (std::size_t j = 0; j < x_.size(); ++j) {
    const double w = weight_[j] / sum;
    weight_[j] = w;
    mx += w * x_[j];
    my += w * y_[j];
    ms += w * scale_[j];
    sin_sum += w * std::sin(offset_[j]);
    cos_sum += w * std::cos(offset_[j]);
    sum2 += w * w;
    floor_votes_[floor_[j]] += w;
  }
  distance_weight_.clear();
  for (std::size_t j = 0; j < x_.size(); ++j) {
    distance_weight_.emplace_back(std::hypot(x_[j] - mx, y_[j] - my), weight_[j]);
  }
  std::sort(distance_weight_.begin(), distance_weight_.end());
  double acc = 0.0, r95 = 0.0;
  for (const auto& [d, w] : distance_weight_) {
    acc += w;
    r95 = d;
    if (acc >= 0.95) break;
  }
  const auto best_floor = static_cast<std::size_t>(
      std::max_element(floor_votes_.begin(), floor_votes_.end()) - floor_votes_.begin());
  estimate_.x_m = mx;
  estimate_.y_m = my;
  estimate_.r95_m = r95;
  estimate_.floor = FloorNumber(best_floor);
  estimate_.has_floor = !map_floors_.empty();
  estimate_.heading_offset_rad = std::atan2(sin_sum, cos_sum);
  estimate_.step_scale = ms;
  estimate_.effective_fraction = 1.0 / (sum2 * static_cast<double>(x_.size()));
}

}  // namespace apmap::position
