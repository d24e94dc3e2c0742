// Synthetic walks for the navigation tests (the GTSAM "scenario" pattern): an analytic
// trajectory of a walker → consistent accelerometer and gyroscope samples → estimator →
// comparison with the known truth.
//
// The walker starts at a known position and heading, optionally stands still first, then
// walks straight segments of whole steps (constant step period and length) and turns in place
// between segments with a smooth (raised-cosine) yaw rate, so the yaw angle is a smooth
// function of time. The phone keeps a fixed orientation relative to the walker (q_person_body:
// in the hand, tilted in the hand, or upright in a trouser pocket), and the walker's frame is
// level: x right, y forward, z up, so q_local_person = Rz(ψ) with ψ the heading.
//
// Specific force: f_local = (0, 0, g) + bounce, bounce = A·sin(2π(t − t_k)/T) vertical during
// every step k (one full cycle per step: one magnitude peak per step), f_body = q_body_local ⊙
// f_local. Gyroscope: ω_body = q_body_person ⊙ (0, 0, ψ̇) + bias + noise. Samples at a fixed
// rate with seeded white Gaussian noise.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "apmap/core/quaternion.h"
#include "apmap/core/samples.h"

namespace apmap::nav::testing {

enum class PhoneMount {
  kHandFlat,    // screen up, top of the phone forward: body = person frame
  kHandTilted,  // in the hand, pitched up 35° towards the face and rolled 10°
  kPocket,      // upright in a front pocket: body y down, screen facing forward
};

Quaternion PersonToBody(PhoneMount mount);  // q_person_body

struct WalkSegment {
  int steps = 10;               // whole steps walked straight
  double turn_after_rad = 0.0;  // turn in place after the segment, counter-clockwise > 0
};

struct SyntheticWalkSettings {
  Eigen::Vector2d start_m = Eigen::Vector2d::Zero();
  double start_heading_rad = 0.0;
  std::vector<WalkSegment> segments;
  double still_s = 0.0;          // standing still before the first step
  double step_period_s = 0.55;   // T
  double step_length_m = 0.8;    // true step length
  double turn_duration_s = 1.5;  // time per turn
  double end_still_s = 1.0;      // standing still after the last segment
  double rate_hz = 100.0;
  double bounce_mps2 = 2.5;  // A
  PhoneMount mount = PhoneMount::kHandFlat;
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();
  double gyro_noise_radps = 0.0;  // per-sample std
  double accel_noise_mps2 = 0.0;  // per-sample std
  std::uint32_t seed = 1;
};

struct SyntheticWalk {
  std::vector<Vec3Sample> accel;                  // m/s², body
  std::vector<Vec3Sample> gyro;                   // rad/s, body
  std::vector<double> step_times_s;               // end of each step (the foot strike)
  std::vector<Eigen::Vector2d> step_positions_m;  // true position after each step
  std::vector<double> step_headings_rad;          // true heading during each step
  std::vector<TruthPoint> truth;                  // start, every step end, end: t, x, y
  double end_heading_rad = 0.0;
  Eigen::Vector2d end_m = Eigen::Vector2d::Zero();
  double duration_s = 0.0;
};

SyntheticWalk GenerateWalk(const SyntheticWalkSettings& settings);

// Convenience: a closed square walk of `side_steps` steps per side with 90° left turns.
SyntheticWalkSettings SquareWalk(int side_steps, PhoneMount mount);

}  // namespace apmap::nav::testing
