#include "apmap/imu/imu_log_simulation.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "apmap/core/sensor_limits.h"
#include "apmap/imu/random.h"

namespace apmap::imu {

SimulatedImuLog SimulateImuLog(const Scenario& scenario, const ImuErrorModel& errors,
                               const SamplingModel& sampling, std::uint64_t seed) {
  SampleClock clock(sampling, RunSeed(seed, 0));
  SensorErrorGenerator gyro(errors.gyro, RunSeed(seed, 1));
  SensorErrorGenerator accel(errors.accel, RunSeed(seed, 2));
  SimulatedImuLog log;
  const auto expected =
      static_cast<std::size_t>(std::ceil(scenario.duration_s() * sampling.rate_hz)) + 1;
  log.accel.reserve(expected);
  log.gyro.reserve(expected);
  for (double t = clock.Next(); t <= scenario.duration_s(); t = clock.Next()) {
    const TrajectoryState truth = scenario.At(t);
    log.gyro.push_back({t, gyro.Apply(truth.omega_body)});
    log.accel.push_back({t, accel.Apply(truth.specific_force_body)});
    // What no phone can measure is refused, not written as rows every reader drops.
    if (!WithinRange(log.gyro.back().value, kMaxGyroRadps) ||
        !WithinRange(log.accel.back().value, kMaxAccelMps2)) {
      std::ostringstream what;
      what << "simulated IMU: the sample at t = " << t << " s is beyond a phone IMU's range (±"
           << kMaxGyroRadps << " rad/s, ±" << kMaxAccelMps2
           << " m/s² per axis, core/sensor_limits.h): check the scenario and the noise "
              "parameters";
      throw std::invalid_argument(what.str());
    }
  }
  log.step_times_s = scenario.StepTimes();
  return log;
}

}  // namespace apmap::imu
