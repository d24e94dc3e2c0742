// The heatmap figure of one located AP (ap_heatmap.h, thesis Figures 10.3/10.4) from its
// ApResult: the result's kept grid normalised to its peak (locate/grid_normalisation.h, in the
// grid's domain), the measurements used, the estimate, and the truth when known. Needs the
// result's grid and used measurements, i.e. LocateSettings::keep_grids.
#pragma once

#include <optional>
#include <utility>

#include "apmap/formats/plots/ap_heatmap.h"
#include "apmap/locate/ap_locator.h"
#include "apmap/locate/grid_normalisation.h"

namespace apmap::formats {

// Title "<bssid> <ssid> (<method>)". An empty grid gives a spec with no cells.
HeatmapSpec ApHeatmapSpec(const locate::ApResult& result, locate::GridDomain domain,
                          const std::optional<std::pair<double, double>>& truth_m);

}  // namespace apmap::formats
