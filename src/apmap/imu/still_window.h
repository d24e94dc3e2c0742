// The still start of a recording: the samples within still_s of the first one, from which a
// gyroscope's constant bias is the idle mean (thesis §3.2.2, Table 3.5) before a rotation test
// (§3.2.3, `apmap calibrate rotation --still-s`).
#pragma once

#include <span>

#include "apmap/core/samples.h"

namespace apmap::imu {

// The leading samples (time order) with t − t_first ≤ still_s, s: at least the first one when
// still_s ≥ 0; empty for an empty input or a negative still_s.
std::span<const Vec3Sample> StillWindow(std::span<const Vec3Sample> samples, double still_s);

}  // namespace apmap::imu
