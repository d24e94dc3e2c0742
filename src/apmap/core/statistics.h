// Order statistics used by every evaluation (median, p90 of errors).
//
// Quantile(values, p) = v_(⌊h⌋) + (h − ⌊h⌋)·(v_(⌊h⌋+1) − v_(⌊h⌋)), h = p·(N − 1), v sorted:
// linear interpolation between order statistics (Hyndman & Fan type 7, numpy's default), so
// results compare one-for-one with the usual Python tools.
#pragma once

#include <vector>

namespace apmap {

// p in [0, 1] (clamped). NaN for an empty input.
double Quantile(std::vector<double> values, double p);

}  // namespace apmap
