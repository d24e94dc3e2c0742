// Golden-section search for the minimum of a unimodal function of one variable on [lo, hi]
// (Kiefer 1953; Press et al., Numerical Recipes 3rd ed. §10.2).
//
// Two interior points a = hi − g·(hi − lo), b = lo + g·(hi − lo), g = (√5 − 1)/2 ≈ 0.618; the
// bracket keeps the side of the lower value, so each iteration shrinks it by g and costs one
// evaluation (the other interior point is reused). After k iterations the bracket is
// (hi − lo)·g^k wide and its midpoint is returned: [0.4, 1.2] with 20 iterations brackets the
// minimum to 0.8 m · 0.618^20 ≈ 5 µm. Needs no derivative, so it suits noisy or piecewise
// constant costs such as a median error; a function that is not unimodal gives a local minimum.
#pragma once

#include <functional>

namespace apmap {

struct GoldenSectionResult {
  double x = 0.0;       // midpoint of the final bracket
  int evaluations = 0;  // calls of the function: 2 + iterations
};

// lo < hi, iterations ≥ 0 (not checked: the caller's interval is a constant). progress, when
// set, is called before every evaluation with the number of evaluations done so far.
GoldenSectionResult MinimizeGoldenSection(const std::function<double(double)>& f, double lo,
                                          double hi, int iterations,
                                          const std::function<void(int)>& progress = {});

}  // namespace apmap
