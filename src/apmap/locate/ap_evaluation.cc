#include "apmap/locate/ap_evaluation.h"

#include <algorithm>
#include <map>

#include "apmap/core/statistics.h"

namespace apmap::locate {

ApEvaluation EvaluateAps(std::span<const EstimatedAp> estimates, std::span<const KnownAp> truth) {
  std::map<std::string, const EstimatedAp*> by_bssid;
  for (const EstimatedAp& e : estimates) by_bssid[e.bssid] = &e;
  ApEvaluation ev;
  std::vector<double> errors;
  std::size_t inside = 0;
  for (const KnownAp& t : truth) {
    ApErrorRow row;
    row.bssid = t.bssid;
    row.true_x_m = t.x_m;
    row.true_y_m = t.y_m;
    const auto it = by_bssid.find(t.bssid);
    if (it != by_bssid.end() && std::isfinite(it->second->x_m) && std::isfinite(it->second->y_m)) {
      const EstimatedAp& e = *it->second;
      row.estimated = true;
      row.est_x_m = e.x_m;
      row.est_y_m = e.y_m;
      row.error_m = std::hypot(e.x_m - t.x_m, e.y_m - t.y_m);
      row.a_m2 = e.a_m2;
      row.area95_m2 = e.area95_m2;
      row.r95_m = e.r95_m;
      if (std::isfinite(e.r95_m)) {
        row.inside95 = row.error_m <= e.r95_m;
        ++ev.with_r95;
        if (*row.inside95) ++inside;
      }
      errors.push_back(row.error_m);
      ++ev.estimated;
    } else {
      ++ev.missing;
    }
    ev.rows.push_back(std::move(row));
  }
  if (!errors.empty()) {
    ev.median_m = Quantile(errors, 0.5);
    ev.p90_m = Quantile(errors, 0.9);
    ev.max_m = *std::max_element(errors.begin(), errors.end());
    double s = 0.0;
    for (double e : errors) s += e;
    ev.mean_m = s / static_cast<double>(errors.size());
  }
  if (ev.with_r95 > 0) {
    ev.inside95_fraction = static_cast<double>(inside) / static_cast<double>(ev.with_r95);
  }
  std::sort(errors.begin(), errors.end());
  ev.sorted_errors_m = std::move(errors);
  return ev;
}

}  // namespace apmap::locate
