// Small dense linear least squares, min ‖X·β − y‖², solved by column-pivoting Householder QR
// (Eigen), used e.g. for the navigation error model e(t, d) = c + k1·t + k2·d of thesis §8.4,
// where β = (XᵀX)⁻¹Xᵀy. QR gives the same β without squaring the condition number.
#pragma once

#include <Eigen/Core>

namespace apmap {

struct LeastSquaresSummary {
  Eigen::VectorXd coefficients;  // β, one per column of X
  double residual_std = 0.0;     // sqrt(Σr²/(N − p)); 0 when N ≤ p
  int rank = 0;                  // numerical rank of X
  bool usable = false;           // false when X is rank deficient or N < p
};

// Never throws: a rank-deficient or empty problem returns usable = false.
LeastSquaresSummary SolveLeastSquares(const Eigen::MatrixXd& x, const Eigen::VectorXd& y);

}  // namespace apmap
