#include "apmap/locate/grid_normalisation.h"

#include <algorithm>
#include <cmath>

namespace apmap::locate {

std::vector<double> NormaliseToPeak(const Grid& grid, GridDomain domain) {
  std::vector<double> out;
  if (grid.values.empty()) return out;
  const double vmax = *std::max_element(grid.values.begin(), grid.values.end());
  out.reserve(grid.values.size());
  for (const double v : grid.values) {
    if (domain == GridDomain::kLogLikelihood) {
      out.push_back(std::exp(v - vmax));
    } else {
      out.push_back(vmax > 0.0 ? v / vmax : 0.0);
    }
  }
  return out;
}

}  // namespace apmap::locate
