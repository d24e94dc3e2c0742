#include "apmap/formats/plots/ap_result_heatmap.h"

#include <fmt/format.h>

namespace apmap::formats {

HeatmapSpec ApHeatmapSpec(const locate::ApResult& r, locate::GridDomain domain,
                          const std::optional<std::pair<double, double>>& truth_m) {
  const locate::Grid& g = r.grid;
  HeatmapSpec spec;
  spec.title = fmt::format("{} {} ({})", r.bssid, r.ssid,
                           r.method ? locate::MethodName(*r.method) : "no estimate");
  spec.x0_m = g.spec.x0_m;
  spec.y0_m = g.spec.y0_m;
  spec.res_m = g.spec.res_m;
  spec.nx = g.spec.nx;
  spec.ny = g.spec.ny;
  spec.values = locate::NormaliseToPeak(g, domain);
  for (const locate::Reading& m : r.used) {
    spec.meas_x_m.push_back(m.x_m);
    spec.meas_y_m.push_back(m.y_m);
  }
  spec.est_x_m = r.x_m;
  spec.est_y_m = r.y_m;
  spec.truth = truth_m;
  return spec;
}

}  // namespace apmap::formats
