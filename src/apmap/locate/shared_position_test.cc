#include "apmap/locate/shared_position_test.h"

#include <algorithm>
#include <cmath>

namespace apmap::locate {

bool SharedPositionFits(const JointEstimate& shared, std::span<const JointEstimate> alone,
                        int min_points) {
  double ssr = 0.0, dof = 0.0;
  for (const JointEstimate& a : alone) {
    if (a.ok) {
      ssr += a.ssr_db2;
      dof += std::max(a.points - a.unknowns, 1);
    } else if (a.points >= min_points) {
      return false;  // it failed for another reason (grid too large)
    }
  }
  const double s2 =
      dof > 0.0 ? std::max(ssr / dof, 0.25)
                : std::max(shared.ssr_db2 / std::max(shared.points - shared.unknowns, 1), 0.25);
  const double df = 2.0 * static_cast<double>(alone.size() - 1);
  constexpr double kZ999 = 3.090232306167813;
  const double w = 2.0 / (9.0 * df);
  const double quantile = df * std::pow(1.0 - w + kZ999 * std::sqrt(w), 3.0);
  return (shared.ssr_db2 - ssr) / s2 <= quantile;
}

}  // namespace apmap::locate
