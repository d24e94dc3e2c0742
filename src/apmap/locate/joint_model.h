// The pieces of the joint estimator (joint_estimator.h) that know the path-loss model: binning,
// the closed-form (C, n) fit at a fixed position with priors, and the robust Ceres refinement
// of a shared position with one (C, n) per group of measurements (one group per BSSID of a
// physical AP). Internal to apmap::locate; exposed in a header for the estimator and tests.
//
// Model (thesis §9.1 with a vertical offset h): R = C − 10·n·log10 r, r = sqrt(|p − m|² + h²).
#pragma once

#include <Eigen/Dense>
#include <span>
#include <vector>

#include "apmap/locate/grid.h"
#include "apmap/locate/reading.h"

namespace apmap::locate {

struct JointSettings;

// A place (cell centre, local frame) where the phone scanned but never heard the BSSID.
struct MissPoint {
  double x = 0.0, y = 0.0;
};

namespace joint {

// Mean position and RSSI of the measurements in one bin_m square.
struct Bin {
  double x = 0.0, y = 0.0, rssi = 0.0;
  int count = 0;
};
std::vector<Bin> BinMeasurements(std::span<const Reading> readings, double bin_m);

// Gaussian priors on n and C as penalties in dB²: w_n·(n − n0)² + w_c·(C − c0)² (w = 0: none).
struct Priors {
  double w_n = 0.0, n0 = 0.0, w_c = 0.0, c0 = 0.0;
  double Penalty(double c, double n) const {
    return w_n * (n - n0) * (n - n0) + w_c * (c - c0) * (c - c0);
  }
};

// Sums over one group's bins that do not depend on the position.
struct GroupSums {
  double sw = 0.0, sr = 0.0, srr = 0.0;
};
GroupSums SumsOf(std::span<const Bin> bins);

struct FitAtPoint {
  double c = 0.0, n = 0.0;
  double ssr = 0.0;   // Σ residual², dB²
  double cost = 0.0;  // ssr + the priors' penalty
};

// Best (C, n) of one group at the position whose log-distances give sl = Σl, sll = Σl²,
// srl = ΣR·l (l = log10 r), within the settings' box on n and C.
FitAtPoint FitSums(const GroupSums& g, double sl, double sll, double srl, const JointSettings& s,
                   const Priors& priors);

// Negative information (thesis §11.2.4): a place where the phone scanned but never heard this
// BSSID. With the fitted (C, n) the predicted RSSI there is R̂ = C − 10 n log10 r; the reading
// was missing because it fell below the receiver's floor R_f (shadowing σ) or because the scan
// missed it anyway (probability q, busy channels, short dwell):
//   P(miss | p) = q + (1 − q)·Φ((R_f − R̂)/σ).
struct MissModel {
  MissModel(double floor_dbm, double sigma_db, double q);  // tabulates log P over z
  double floor_dbm;                                        // R_f
  double sigma_db;                                         // σ
  double q;                                                // miss probability of an audible AP
  // log(q + (1 − q)·Φ(z)) at z = −8 … 8 in steps of 1/100 (linear interpolation between;
  // log q below, 0 above: |error| < 1e-5).
  std::vector<double> log_p;
  double LogP(double z) const;
};
double MissLogLikelihood(std::span<const MissPoint> misses, double px, double py, double c,
                         double n, double h2, const MissModel& model);

// One group of bins with its own (C, n) and priors, and the places where it was not heard.
struct BinGroup {
  std::vector<Bin> bins;
  GroupSums sums;
  Priors priors;
  std::vector<MissPoint> misses;
};

// Robust refinement of the shared (x, y) and each group's (C, n) from a start, boxed to the
// grid and the bounds of n and C. information: Gauss–Newton information of the residuals
// without the loss, parameters ordered (x, y, C_0, n_0, C_1, n_1, …) (empty unless asked).
struct Refined {
  bool usable = false;
  double x = 0.0, y = 0.0;
  std::vector<double> c, n;
  Eigen::MatrixXd information;
};
// groups[g].bins may be empty (that group's C, n then stay at their start). start_c/start_n
// have one value per group.
// The misses enter with the weight of residual std s_db (so that the objective is the profile
// log-likelihood of joint_estimator.h up to a constant factor).
Refined RefineFit(std::span<const BinGroup> groups, double x0, double y0,
                  std::span<const double> start_c, std::span<const double> start_n,
                  const JointSettings& s, const GridSpec& spec, double h, bool want_information,
                  const MissModel& miss_model, double s_db);

}  // namespace joint
}  // namespace apmap::locate
