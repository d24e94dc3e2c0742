// Log-distance path-loss model of thesis §9.1.2 and its least-squares fit (§9.2.2, Table 9.1).
//
//   R = C − 10·n·log10(d)            (9.1.1)   RSSI R in dBm at distance d in m
//   d = 10^((C − R) / (10·n))        (9.1.2)
//
// C is the RSSI expected at 1 m, n the propagation exponent (2 = free space, ~4 = dense
// office). Fitting (C, n) from (d, R) pairs is linear least squares in the columns
// [1, −10·log10 d]; the residual standard deviation is the model's RSSI scatter in dB.
#pragma once

#include <cstddef>
#include <span>

namespace apmap::radio {

// The thesis' fixed parameters (§10.1.3): C = −30 dBm, n = 3.75.
struct PathLossModel {
  double c_dbm = -30.0;  // RSSI at 1 m, dBm; any finite value
  double n = 3.75;       // propagation exponent, > 0

  // Expected RSSI at distance d_m (> 0; values below 1e-3 m are clamped to 1e-3 m).
  double RssiAtDistance(double d_m) const;
  // Distance whose expected RSSI is rssi_dbm (9.1.2); finite and > 0 for finite input.
  double DistanceFromRssi(double rssi_dbm) const;
};

struct PathLossFit {
  PathLossModel model;
  double residual_std_db = 0.0;  // sqrt(Σr²/(N − 2)), dB
  std::size_t count = 0;         // pairs used (finite, d > 0)
  bool usable = false;           // false with < 3 pairs or all distances equal
};

// Fits C and n to (distance, RSSI) pairs; pairs with d ≤ 0 or non-finite values are ignored.
// Never throws: an unusable problem returns usable = false and the default model.
PathLossFit FitPathLoss(std::span<const double> distances_m, std::span<const double> rssi_dbm);

}  // namespace apmap::radio
