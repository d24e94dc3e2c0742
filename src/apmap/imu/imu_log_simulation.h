// A simulated phone: a scenario's true motion sampled by a clock and corrupted by an error
// model (imu_simulator.h), giving accelerometer and gyroscope logs in apmap's sample type.
#pragma once

#include <cstdint>
#include <vector>

#include "apmap/core/samples.h"
#include "apmap/imu/imu_simulator.h"
#include "apmap/imu/scenario.h"

namespace apmap::imu {

struct SimulatedImuLog {
  std::vector<Vec3Sample> accel;  // m/s²
  std::vector<Vec3Sample> gyro;   // rad/s (same event times as accel)
  std::vector<double> step_times_s;
};

// Both sensors share the event times. Seeds: the clock, gyro and accel streams are derived
// from seed. Throws std::invalid_argument for a bad model (see the constructors).
SimulatedImuLog SimulateImuLog(const Scenario& scenario, const ImuErrorModel& errors,
                               const SamplingModel& sampling, std::uint64_t seed);

}  // namespace apmap::imu
