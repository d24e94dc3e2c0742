// Synthetic accelerometer signals for step-detection tests (GTSAM's scenario pattern: a known
// trajectory, a simulated sensor, compare the estimate with the truth).
//
// Walk model: the phone is held at a fixed, arbitrary attitude; its specific force is gravity
// (9.80665 m/s² up) plus a vertical acceleration that is periodic with the steps,
//   a_v(t) = A_k sin(2π (t − t_k) / P_k) + 0.3 A_k sin(4π (t − t_k) / P_k)   for step k,
// one full period per step (P_k = the step's duration, jittered around 1 / cadence; A_k the
// step's amplitude, alternating left/right by a factor and jittered), plus white noise per
// axis, sampled at event times (nominal rate with jitter). Standing still before and after.
// Each step has one maximum of |a|; the last step stops after its maximum (half a period, back
// at gravity), so that the walk has exactly `steps` rising flanks and maxima.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "apmap/core/samples.h"
#include "apmap/core/units.h"

namespace apmap::testing {

struct WalkSpec {
  double rate_hz = 100.0;          // nominal accelerometer event rate
  double rate_jitter_s = 0.003;    // ± uniform jitter of each event time
  double still_before_s = 5.0;     // standing still before the first step
  double still_after_s = 5.0;      // standing still after the last step
  int steps = 100;                 // steps taken (the known answer)
  double cadence_hz = 1.8;         // steps per second
  double period_jitter = 0.05;     // relative ± jitter of each step's duration
  double amplitude_mps2 = 2.0;     // A of the stronger (left) step
  double right_left_ratio = 0.6;   // amplitude of right steps relative to left ones
  double amplitude_jitter = 0.15;  // relative ± jitter of each step's amplitude
  double noise_mps2 = 0.05;        // white noise σ per axis
  unsigned seed = 1;
};

inline std::vector<Vec3Sample> SimulateWalk(const WalkSpec& spec) {
  std::mt19937 rng(spec.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, spec.noise_mps2);

  // Step boundaries and amplitudes.
  std::vector<double> start_s, period_s, amplitude;
  double t = spec.still_before_s;
  for (int k = 0; k < spec.steps; ++k) {
    const double p = (1.0 + spec.period_jitter * unit(rng)) / spec.cadence_hz;
    const double a = spec.amplitude_mps2 * (k % 2 == 0 ? 1.0 : spec.right_left_ratio) *
                     (1.0 + spec.amplitude_jitter * unit(rng));
    start_s.push_back(t);
    period_s.push_back(p);
    amplitude.push_back(a);
    t += p;
  }
  period_s.back() *= 0.5;  // the last step ends after its maximum (phase π)
  const double end_s = start_s.back() + period_s.back() + spec.still_after_s;

  // A fixed attitude: the phone tilted in a pocket.
  const Eigen::Matrix3d r_body_world = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitX()) *
                                        Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitY()) *
                                        Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ()))
                                           .toRotationMatrix();

  std::vector<Vec3Sample> out;
  std::size_t k = 0;
  for (int i = 0;; ++i) {
    const double ti = i / spec.rate_hz + spec.rate_jitter_s * unit(rng);
    if (ti > end_s) break;
    while (k < start_s.size() && ti >= start_s[k] + period_s[k]) ++k;
    double vertical = 0.0;
    if (k < start_s.size() && ti >= start_s[k]) {
      const double full_period_s = k + 1 == start_s.size() ? 2.0 * period_s[k] : period_s[k];
      const double phase = 2.0 * kPi * (ti - start_s[k]) / full_period_s;
      vertical = amplitude[k] * (std::sin(phase) + 0.3 * std::sin(2.0 * phase));
    }
    const Eigen::Vector3d f_world(0.0, 0.0, kStandardGravity + vertical);
    Vec3Sample s;
    s.t_s = ti;
    s.value = r_body_world * f_world + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    out.push_back(s);
  }
  return out;
}

// A phone lying on a table: gravity along body z, white noise, optional bumps (a half-sine of
// bump_mps2 lasting bump_duration_s, every bump_interval_s, the first at 1 s: knocks on the
// table, or the phone nudged and picked up).
inline std::vector<Vec3Sample> SimulateTable(double duration_s, double noise_mps2, double bump_mps2,
                                             double bump_duration_s, double bump_interval_s,
                                             unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_mps2);
  std::vector<Vec3Sample> out;
  for (int i = 0; i / 100.0 <= duration_s; ++i) {
    const double t = i / 100.0;
    double bump = 0.0;
    if (bump_mps2 > 0.0 && t >= 1.0) {
      const double since = std::fmod(t - 1.0, bump_interval_s);
      if (since < bump_duration_s) bump = bump_mps2 * std::sin(kPi * since / bump_duration_s);
    }
    Vec3Sample s;
    s.t_s = t;
    s.value = Eigen::Vector3d(noise(rng), noise(rng), kStandardGravity + bump + noise(rng));
    out.push_back(s);
  }
  return out;
}

}  // namespace apmap::testing
