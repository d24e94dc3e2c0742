// The default method of `apmap locate` ("field", issue 8): three votes for one AP's position
// and their geometric median, with a 95 % radius that carries the model discrepancy.
//
// Votes, each failing in its own regime:
//   1. the log-distance fit with a Gaussian-process discrepancy and a prior that APs are
//      mostly near the reading places (field_estimator.h): near and far APs;
//   2. the joint fit with independent residuals (joint_estimator.h), when its refinement is
//      well conditioned — else the ichnaea-weighted centroid of the 10 strongest readings
//      (a rejected fit never votes with its grid cell: issue 8 measured those 3× worse);
//   3. the peak of the readings smoothed without a model (field_estimator.h step 5; the
//      strongest reading without its single-scan noise): the near regime, three quarters of
//      real APs.
// The estimate is their geometric median (geometric_median.h): where two votes agree it
// follows them (two model fits that put a far AP outside the walked area keep it there), and
// no single vote can drag it away.
//
// 95 % radius: r95² = r_fit² + (k·s)² + r_h² + r_e² + r_line², combined as independent errors:
//   r_fit  the radius of the disc about the estimate that holds 95 % of vote 1's posterior
//          (statistical error with correlated shadowing; it also spans both modes of a
//          mirror-ambiguous posterior, an AP beside a straight walk);
//   s      the largest distance of a vote from the estimate. For three independent 2-D
//          Gaussian votes of per-axis σ its mean is 1.73σ (Monte Carlo), so k = 2.45/1.73 =
//          1.42 turns it into a 95 % radius (2.45σ): the votes' disagreement is the
//          measured model discrepancy;
//   r_h    2.0 m = 2.45 × 0.8 m: the AP–phone height difference is unknown (ceilings 2.5–3 m,
//          shelves, phones at 1–1.5 m) around the assumed h = 1 m; the peak of the field is
//          blurred horizontally by about that much.
//   r_e    1.95·ē: ē the median e_m of the 10 strongest readings (their dead-reckoning error,
//          0 for surveyed places). e(t, d) is a mean distance error (thesis §8.4); for a 2-D
//          Gaussian the mean radial error is 1.25σ and the 95 % radius 2.45σ, so 1.95·ē.
//   r_line the across-track offset a near-collinear survey cannot observe (LineDegeneracyRadius).
//          RSSI sees an AP at p only through the squared distances r_i² = |p − m_i|² + h². Move
//          p by δ along a unit vector u and re-choose h so that the mean r_i² is kept: what is
//          left is Δr_i² = −2δ·u·(m_i − m̄), zero for every place when the places lie on a line
//          along ⊥u. So from a line survey only D² = d² + h² is measured (d the AP's offset
//          from the line): with the true h anywhere in [0, ĥ] the AP may be within ±D of the
//          line, either side (the mirror), i.e. up to |d| + D from the estimate — and the
//          place prior, which holds the estimate on the line, says nothing the data confirm.
//          Places spread by σ_⊥ across the line break this: the full shift leaves a relative
//          squared-distance mismatch m = 2σ_⊥·D / D² = 2σ_⊥/D at the places that see the AP
//          (weights 1/r_i⁴, the Fisher information of RSSI about r_i², since
//          ∂RSSI/∂r² = −5n/(ln 10·r²)), against a relative accuracy of r² from one RSSI of
//          ln 10·σ/(5n) ≈ 0.7–1.1 (σ 4–6 dB shadowing, n = 2.5), i.e. of order 1. As a
//          Gaussian update of the degenerate range by data of that relative accuracy, the share
//          of its variance left is c = 1/(1 + m²), so r_line = √c·(|d| + D), with σ_⊥, m̄ and
//          the axis from the 1/r⁴-weighted places about the estimate, d its offset from that
//          axis and h vote 1's fitted height. A 2-D grid around the AP has σ_⊥ ≳ D/2 and
//          r_line ≲ 0.7·D ≈ h; a corridor (σ_⊥ 0.3 m, D 2.5 m) keeps c ≈ 0.95. (Geometric
//          dilution of precision in the sense of Langley 1999, GPS World 10(5); the d–h trade
//          is the classic "range-only from a straight baseline" ambiguity.)
// Fewer than min_points bins: the centroid of the 10 strongest (flag fallback), with
// r95² = (k·spread of those readings about it)² + r_h² + r_e², but at least the range of the
// strongest reading, 10^((C − R_max)/(10·2.5)) with C the site prior (else −35 dBm): without a
// fit nothing says how far from its few reading places the AP is (one place: spread 0).
#pragma once

#include <span>
#include <string>

#include "apmap/core/measurement.h"
#include "apmap/locate/field_estimator.h"
#include "apmap/locate/geometric_median.h"
#include "apmap/locate/joint_estimator.h"
#include "apmap/locate/joint_model.h"

namespace apmap::locate {

struct FieldMethodResult {
  bool ok = false;        // false only without measurements
  bool fallback = false;  // the centroid of the 10 strongest, no fit
  double x_m = 0.0, y_m = 0.0;
  double r95_m = 0.0, area95_m2 = 0.0;
  double c_dbm = 0.0, n = 0.0;  // of vote 1 (NaN on fallback)
  double r95_line_m = 0.0;      // r_line, the degenerate-geometry term of r95 (0 on fallback)
  std::string note;             // why a fallback, or which votes were used
};

inline constexpr double kVoteSpreadTo95 = 1.42;  // k above
inline constexpr double kHeightBlur95M = 2.0;    // r_h above
inline constexpr double kReadingError95 = 1.95;  // r_e above, per metre of e
// A fallback's range: RSSI at 1 m of a WiFi AP of ~17 dBm EIRP after 40 dB free-space loss at
// 2.4 GHz and ~10 dB of body and antenna loss; n the prior mean of field_estimator.
inline constexpr double kNominalC1mDbm = -35.0;
inline constexpr double kNominalN = 2.5;

// r_line of the 95 % radius (above) for an estimate at (x_m, y_m), height_m above the phones,
// from the distinct reading places (fewer than two: all zero).
struct LineDegeneracy {
  double perpendicular_spread_m = 0.0;  // σ_⊥ of the weighted places
  double offset_m = 0.0;                // d: signed offset from their principal axis
  double distance_m = 0.0;              // D = √(d² + h²)
  double collinearity = 0.0;            // c = 1 / (1 + (2σ_⊥/D)²)
  double r95_m = 0.0;                   // r_line = √c·(|d| + D)
};
LineDegeneracy LineDegeneracyRadius(std::span<const Point2> places, double x_m, double y_m,
                                    double height_m);

// joint: settings of vote 2 (its c_prior_dbm/std also set vote 1's prior on C).
FieldMethodResult LocateFieldMethod(std::span<const Reading> readings, const FieldSettings& field,
                                    const JointSettings& joint,
                                    std::span<const MissPoint> misses = {});
// The same for Measurements (converted: reading.h).
FieldMethodResult LocateFieldMethod(std::span<const Measurement> measurements,
                                    const FieldSettings& field, const JointSettings& joint,
                                    std::span<const MissPoint> misses = {});

}  // namespace apmap::locate
