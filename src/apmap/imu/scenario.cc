#include "apmap/imu/scenario.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace apmap::imu {
namespace {

class StillScenario : public Scenario {
 public:
  StillScenario(double duration_s, const Quaternion& q, double g)
      : duration_s_(duration_s), q_(q.normalized()), g_(g) {}
  TrajectoryState At(double t_s) const override {
    TrajectoryState s;
    s.t_s = std::clamp(t_s, 0.0, duration_s_);
    s.q_world_body = q_;
    s.specific_force_body = q_.conjugate() * Vector3(0.0, 0.0, g_);
    return s;
  }
  double duration_s() const override { return duration_s_; }

 private:
  double duration_s_;
  Quaternion q_;
  double g_;
};

class ConstantRotationScenario : public Scenario {
 public:
  ConstantRotationScenario(double duration_s, const Quaternion& q0, const Vector3& omega, double g)
      : duration_s_(duration_s), q0_(q0.normalized()), omega_(omega), g_(g) {}
  TrajectoryState At(double t_s) const override {
    TrajectoryState s;
    s.t_s = std::clamp(t_s, 0.0, duration_s_);
    s.q_world_body = (q0_ * QuaternionFromRotationVector(omega_ * s.t_s)).normalized();
    s.omega_body = omega_;
    s.specific_force_body = s.q_world_body.conjugate() * Vector3(0.0, 0.0, g_);
    return s;
  }
  double duration_s() const override { return duration_s_; }

 private:
  double duration_s_;
  Quaternion q0_;
  Vector3 omega_;
  double g_;
};

class WalkScenario : public Scenario {
 public:
  explicit WalkScenario(const WalkSettings& w) : w_(w) {
    // Position by integrating the analytic velocity (Simpson on a 1 ms grid, kept every 10 ms).
    const double h = 0.001;
    const auto n = static_cast<std::size_t>(std::ceil(w_.duration_s / kGrid_s));
    grid_.assign(n + 2, Vector3::Zero());
    Vector3 p = Vector3::Zero();
    double t = 0.0;
    for (std::size_t k = 1; k < grid_.size(); ++k) {
      for (int j = 0; j < 10; ++j) {
        p += h / 6.0 * (Velocity(t) + 4.0 * Velocity(t + 0.5 * h) + Velocity(t + h));
        t += h;
      }
      grid_[k] = p;
    }
  }

  TrajectoryState At(double t_s) const override {
    TrajectoryState s;
    const double t = std::clamp(t_s, 0.0, w_.duration_s);
    s.t_s = t;
    const double heading = Heading(t), heading_rate = HeadingRate(t);
    const double omega_step = 2.0 * kPi * w_.step_hz;
    const double phase = omega_step * t;
    const double v_forward = w_.speed_mps + w_.surge_mps * std::sin(phase);
    const double dv_forward = w_.surge_mps * omega_step * std::cos(phase);
    const Vector3 h(std::cos(heading), std::sin(heading), 0.0);
    const Vector3 h_left(-std::sin(heading), std::cos(heading), 0.0);
    s.v_world = Velocity(t);
    const Vector3 a_world =
        dv_forward * h + v_forward * heading_rate * h_left +
        Vector3(0.0, 0.0, -w_.bounce_m * omega_step * omega_step * std::sin(phase));
    // Body y along the walking direction, screen up: yaw = heading − 90°.
    s.q_world_body = QuaternionFromYaw(heading - 0.5 * kPi);
    s.omega_body = Vector3(0.0, 0.0, heading_rate);
    s.specific_force_body =
        s.q_world_body.conjugate() * (a_world + Vector3(0.0, 0.0, w_.gravity_mps2));
    const double u = t / kGrid_s;
    const auto k = static_cast<std::size_t>(std::min(std::floor(u), double(grid_.size() - 2)));
    const double frac = u - static_cast<double>(k);
    s.p_world = (1.0 - frac) * grid_[k] + frac * grid_[k + 1];
    return s;
  }
  double duration_s() const override { return w_.duration_s; }
  std::vector<double> StepTimes() const override {
    std::vector<double> steps;
    const auto n = static_cast<long>(std::floor(w_.duration_s * w_.step_hz + 1e-9));
    for (long k = 1; k <= n; ++k) steps.push_back(static_cast<double>(k) / w_.step_hz);
    return steps;
  }

 private:
  static constexpr double kGrid_s = 0.01;

  // Each cycle: leg_s straight, then turn_s turning.
  double Heading(double t) const {
    const double cycle = w_.leg_s + w_.turn_s;
    const double turns_done = std::floor(t / cycle);
    const double in_cycle = t - turns_done * cycle;
    double heading = w_.initial_heading_rad + turns_done * w_.turn_rad;
    if (in_cycle > w_.leg_s) {
      const double u = (in_cycle - w_.leg_s) / w_.turn_s;
      heading += w_.turn_rad * (u - std::sin(2.0 * kPi * u) / (2.0 * kPi));
    }
    return heading;
  }
  double HeadingRate(double t) const {
    const double cycle = w_.leg_s + w_.turn_s;
    const double in_cycle = t - std::floor(t / cycle) * cycle;
    if (in_cycle <= w_.leg_s) return 0.0;
    const double u = (in_cycle - w_.leg_s) / w_.turn_s;
    return w_.turn_rad / w_.turn_s * (1.0 - std::cos(2.0 * kPi * u));
  }
  Vector3 Velocity(double t) const {
    const double heading = Heading(t);
    const double omega_step = 2.0 * kPi * w_.step_hz;
    const double v_forward = w_.speed_mps + w_.surge_mps * std::sin(omega_step * t);
    return Vector3(v_forward * std::cos(heading), v_forward * std::sin(heading),
                   w_.bounce_m * omega_step * std::cos(omega_step * t));
  }

  WalkSettings w_;
  std::vector<Vector3> grid_;
};

void CheckDuration(double duration_s) {
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
    throw std::invalid_argument("scenario duration must be positive");
  }
}

}  // namespace

std::unique_ptr<Scenario> MakeStillScenario(double duration_s, const Quaternion& q_world_body,
                                            double gravity_mps2) {
  CheckDuration(duration_s);
  return std::make_unique<StillScenario>(duration_s, q_world_body, gravity_mps2);
}

std::unique_ptr<Scenario> MakeConstantRotationScenario(double duration_s,
                                                       const Quaternion& q0_world_body,
                                                       const Vector3& omega_body,
                                                       double gravity_mps2) {
  CheckDuration(duration_s);
  return std::make_unique<ConstantRotationScenario>(duration_s, q0_world_body, omega_body,
                                                    gravity_mps2);
}

std::unique_ptr<Scenario> MakeWalkScenario(const WalkSettings& w) {
  CheckDuration(w.duration_s);
  if (!(w.speed_mps > 0.0) || !(w.step_hz > 0.0) || !(w.bounce_m >= 0.0) ||
      !(w.surge_mps >= 0.0 && w.surge_mps < w.speed_mps) || !(w.leg_s > 0.0) || !(w.turn_s > 0.0) ||
      !std::isfinite(w.turn_rad) || w.duration_s > 1e6) {
    throw std::invalid_argument("walk scenario settings out of range");
  }
  return std::make_unique<WalkScenario>(w);
}

}  // namespace apmap::imu
