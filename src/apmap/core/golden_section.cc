#include "apmap/core/golden_section.h"

#include <cmath>

namespace apmap {

GoldenSectionResult MinimizeGoldenSection(const std::function<double(double)>& f, double lo,
                                          double hi, int iterations,
                                          const std::function<void(int)>& progress) {
  GoldenSectionResult result;
  const auto evaluate = [&](double x) {
    if (progress) progress(result.evaluations);
    ++result.evaluations;
    return f(x);
  };
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
  double fa = evaluate(a), fb = evaluate(b);
  for (int i = 0; i < iterations; ++i) {
    if (fa < fb) {
      hi = b;
      b = a;
      fb = fa;
      a = hi - g * (hi - lo);
      fa = evaluate(a);
    } else {
      lo = a;
      a = b;
      fa = fb;
      b = lo + g * (hi - lo);
      fb = evaluate(b);
    }
  }
  result.x = 0.5 * (lo + hi);
  return result;
}

}  // namespace apmap
