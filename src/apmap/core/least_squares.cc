#include "apmap/core/least_squares.h"

#include <Eigen/QR>
#include <cmath>

namespace apmap {

LeastSquaresSummary SolveLeastSquares(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  LeastSquaresSummary summary;
  const auto n = x.rows();
  const auto p = x.cols();
  summary.coefficients = Eigen::VectorXd::Zero(p);
  if (n == 0 || p == 0 || y.size() != n || n < p || !x.allFinite() || !y.allFinite()) {
    return summary;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
  summary.rank = static_cast<int>(qr.rank());
  if (summary.rank < p) return summary;
  summary.coefficients = qr.solve(y);
  const Eigen::VectorXd residual = x * summary.coefficients - y;
  if (n > p) {
    summary.residual_std = std::sqrt(residual.squaredNorm() / static_cast<double>(n - p));
  }
  summary.usable = true;
  return summary;
}

}  // namespace apmap
