#include "apmap/radio/path_loss.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "apmap/core/least_squares.h"

namespace apmap::radio {

double PathLossModel::RssiAtDistance(double d_m) const {
  return c_dbm - 10.0 * n * std::log10(std::max(d_m, 1e-3));
}

double PathLossModel::DistanceFromRssi(double rssi_dbm) const {
  return std::pow(10.0, (c_dbm - rssi_dbm) / (10.0 * n));
}

PathLossFit FitPathLoss(std::span<const double> distances_m, std::span<const double> rssi_dbm) {
  PathLossFit fit;
  const std::size_t size = std::min(distances_m.size(), rssi_dbm.size());
  std::vector<std::size_t> used;
  used.reserve(size);
  for (std::size_t i = 0; i < size; ++i) {
    if (std::isfinite(distances_m[i]) && distances_m[i] > 0.0 && std::isfinite(rssi_dbm[i])) {
      used.push_back(i);
    }
  }
  fit.count = used.size();
  if (used.size() < 3) return fit;
  Eigen::MatrixXd x(static_cast<Eigen::Index>(used.size()), 2);
  Eigen::VectorXd y(static_cast<Eigen::Index>(used.size()));
  for (std::size_t row = 0; row < used.size(); ++row) {
    const auto r = static_cast<Eigen::Index>(row);
    x(r, 0) = 1.0;
    x(r, 1) = -10.0 * std::log10(distances_m[used[row]]);
    y(r) = rssi_dbm[used[row]];
  }
  const LeastSquaresSummary ls = SolveLeastSquares(x, y);
  if (!ls.usable) return fit;
  fit.model.c_dbm = ls.coefficients(0);
  fit.model.n = ls.coefficients(1);
  fit.residual_std_db = ls.residual_std;
  fit.usable = true;
  return fit;
}

}  // namespace apmap::radio
