#include "synthetic_walk.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "apmap/core/units.h"

namespace apmap::nav::testing {

Quaternion PersonToBody(PhoneMount mount) {
  switch (mount) {
    case PhoneMount::kHandFlat:
      return Quaternion::Identity();
    case PhoneMount::kHandTilted:
      return Quaternion(Eigen::AngleAxisd(DegToRad(35.0), Eigen::Vector3d::UnitX()) *
                        Eigen::AngleAxisd(DegToRad(10.0), Eigen::Vector3d::UnitY()));
    case PhoneMount::kPocket:
      // −90° about x: body y → −z (top of the phone down), body z → +y (screen forward).
      return Quaternion(Eigen::AngleAxisd(-0.5 * kPi, Eigen::Vector3d::UnitX()));
  }
  return Quaternion::Identity();
}

namespace {

// One phase of the walk: still, a step, or a turn.
struct Phase {
  enum Kind { kStill, kStep, kTurn } kind = kStill;
  double t0 = 0.0;
  double duration = 0.0;
  double heading0 = 0.0;
  double turn = 0.0;
};

}  // namespace

SyntheticWalk GenerateWalk(const SyntheticWalkSettings& s) {
  std::vector<Phase> phases;
  double t = 0.0;
  double heading = s.start_heading_rad;
  auto add = [&](Phase::Kind kind, double duration, double turn) {
    Phase p;
    p.kind = kind;
    p.t0 = t;
    p.duration = duration;
    p.heading0 = heading;
    p.turn = turn;
    phases.push_back(p);
    t += duration;
    heading += turn;
  };
  if (s.still_s > 0.0) add(Phase::kStill, s.still_s, 0.0);
  for (const WalkSegment& seg : s.segments) {
    for (int k = 0; k < seg.steps; ++k) add(Phase::kStep, s.step_period_s, 0.0);
    if (seg.turn_after_rad != 0.0) add(Phase::kTurn, s.turn_duration_s, seg.turn_after_rad);
  }
  add(Phase::kStill, s.end_still_s, 0.0);

  SyntheticWalk walk;
  walk.duration_s = t;
  Eigen::Vector2d pos = s.start_m;
  walk.truth.push_back({0.0, pos.x(), pos.y(), 0, false});
  for (const Phase& p : phases) {
    if (p.kind != Phase::kStep) continue;
    pos += s.step_length_m * Eigen::Vector2d(-std::sin(p.heading0), std::cos(p.heading0));
    walk.step_times_s.push_back(p.t0 + p.duration);
    walk.step_positions_m.push_back(pos);
    walk.step_headings_rad.push_back(p.heading0);
    walk.truth.push_back({p.t0 + p.duration, pos.x(), pos.y(), 0, false});
  }
  walk.truth.push_back({t, pos.x(), pos.y(), 0, false});
  walk.end_m = pos;
  walk.end_heading_rad = heading;

  const Quaternion q_person_body = PersonToBody(s.mount);
  const Quaternion q_body_person = q_person_body.conjugate();
  std::mt19937 rng(s.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double dt = 1.0 / s.rate_hz;
  const auto n = static_cast<std::int64_t>(std::floor(walk.duration_s * s.rate_hz)) + 1;
  std::size_t phase_index = 0;
  walk.accel.reserve(static_cast<std::size_t>(n));
  walk.gyro.reserve(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    const double ti = static_cast<double>(i) * dt;
    while (phase_index + 1 < phases.size() && ti >= phases[phase_index + 1].t0) ++phase_index;
    const Phase& p = phases[phase_index];
    const double u = std::clamp((ti - p.t0) / p.duration, 0.0, 1.0);
    double psi = p.heading0;
    double psi_rate = 0.0;
    double bounce = 0.0;
    if (p.kind == Phase::kTurn) {
      // Raised-cosine rate: ψ = ψ0 + turn·(u − sin(2πu)/(2π)), ψ̇ = turn/D·(1 − cos 2πu).
      psi = p.heading0 + p.turn * (u - std::sin(2.0 * kPi * u) / (2.0 * kPi));
      psi_rate = p.turn / p.duration * (1.0 - std::cos(2.0 * kPi * u));
    } else if (p.kind == Phase::kStep) {
      bounce = s.bounce_mps2 * std::sin(2.0 * kPi * u);
    }
    const Quaternion q_local_body = QuaternionFromYaw(psi) * q_person_body;
    const Eigen::Vector3d f_local(0.0, 0.0, kStandardGravity + bounce);
    Eigen::Vector3d f_body = q_local_body.conjugate() * f_local;
    Eigen::Vector3d w_body = q_body_person * Eigen::Vector3d(0.0, 0.0, psi_rate);
    w_body += s.gyro_bias_radps;
    if (s.gyro_noise_radps > 0.0) {
      w_body += s.gyro_noise_radps * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    }
    if (s.accel_noise_mps2 > 0.0) {
      f_body += s.accel_noise_mps2 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    }
    walk.accel.push_back({ti, f_body});
    walk.gyro.push_back({ti, w_body});
  }
  return walk;
}

SyntheticWalkSettings SquareWalk(int side_steps, PhoneMount mount) {
  SyntheticWalkSettings s;
  s.mount = mount;
  for (int k = 0; k < 4; ++k) s.segments.push_back({side_steps, 0.5 * kPi});
  return s;
}

}  // namespace apmap::nav::testing
