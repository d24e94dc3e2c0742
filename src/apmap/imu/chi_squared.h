// Chi-squared quantiles for confidence intervals of Allan-type deviations (NIST SP 1065 §5.3:
// σ²·edf/χ²(p, edf) ≤ σ²_true ≤ σ²·edf/χ²(1−p, edf)).
//
// χ²(p, ν) is the p-quantile of the chi-squared distribution with ν degrees of freedom, i.e.
// the x with P(ν/2, x/2) = p for the regularised lower incomplete gamma function P, which is
// evaluated by its power series (x < a + 1) or its continued fraction (Lentz) otherwise, and
// inverted by bisection on log x. Accurate to ~1e-12 relative for ν in [0.1, 1e9].
#pragma once

namespace apmap::imu {

// Regularised lower incomplete gamma P(a, x) for a > 0, x ≥ 0 (NaN outside).
double RegularisedGammaP(double a, double x);

// p-quantile of χ² with dof degrees of freedom; p in (0, 1), dof > 0 (NaN outside).
double ChiSquaredQuantile(double p, double dof);

}  // namespace apmap::imu
