// Reading a Monte Carlo drift curve (drift_experiment.h) at a time: the mean drift of the
// first curve point at or after t (within 1 ns, so that t = 15 s finds the point written as
// 15 s), the last point's value after the curve's end, 0 for an empty curve. No interpolation:
// the curve's points are what the CSV holds (every output_period_s, 0.5 s by default).
#pragma once

#include "apmap/imu/drift_experiment.h"

namespace apmap::imu {

double MeanDriftAt(const DriftCurve& curve, double t_s);

}  // namespace apmap::imu
