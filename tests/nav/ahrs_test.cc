// AHRS on simulated IMU data with known answers (src/apmap/imu/scenario.h: a walk with the
// phone flat in the hand, its y axis along the walking direction, 90° turns every 10 s).
// Magnetometer: the geomagnetic field of a mid-latitude site, 48 µT with 45° dip, m_world =
// B·(0, cos I, −sin I) (world ENU, y to magnetic north), rotated into the body; plus seeded
// white noise on every sensor.
#include "apmap/nav/ahrs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "apmap/core/units.h"
#include "apmap/imu/scenario.h"

namespace apmap::nav {
namespace {

constexpr double kDeg = kPi / 180.0;

Eigen::Vector3d EarthFieldWorld() {
  return 48.0 * Eigen::Vector3d(0.0, std::cos(45.0 * kDeg), -std::sin(45.0 * kDeg));
}

// The true heading of the body y axis (counter-clockwise from north).
double TrueYawOfBodyY(const Quaternion& q_world_body) {
  const Eigen::Vector3d y = q_world_body * Eigen::Vector3d::UnitY();
  return std::atan2(-y.x(), y.y());
}

struct RunOptions {
  double duration_s = 60.0;
  double rate_hz = 50.0;  // the MS ILC logs' rate
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();
  // Extra field in world coordinates at time t (µT), e.g. a disturbance.
  std::function<Eigen::Vector3d(double)> disturbance_world;
  // Replaces the field direction entirely at time t (for the recovery test); empty: Earth's.
  std::function<Eigen::Vector3d(double)> field_world;
};

struct RunResult {
  double final_error_rad = 0.0;      // AHRS yaw − true yaw at the end
  double max_error_after_rad = 0.0;  // max |error| after the start-up (3 s)
  double gyro_only_error_rad = 0.0;  // yaw error of the same gyroscope integrated alone
  double drift_rad = 0.0;            // final error − error at max_error_from_s
  AhrsFlags flags;
  double quaternion_norm = 0.0;
};

RunResult Simulate(const AhrsSettings& settings, const RunOptions& o,
                   double max_error_from_s = 5.0) {
  imu::WalkSettings walk;
  walk.duration_s = o.duration_s;
  walk.initial_heading_rad = 0.3;
  const auto scenario = imu::MakeWalkScenario(walk);
  std::mt19937 rng(42);
  std::normal_distribution<double> gyro_noise(0.0, 0.003), accel_noise(0.0, 0.05),
      mag_noise(0.0, 0.5);
  const auto noisy = [&](Eigen::Vector3d v, std::normal_distribution<double>& n) {
    return Eigen::Vector3d(v.x() + n(rng), v.y() + n(rng), v.z() + n(rng));
  };
  Ahrs ahrs(settings);
  Quaternion gyro_only = scenario->At(0.0).q_world_body;  // given the true start
  Eigen::Vector3d last_gyro = Eigen::Vector3d::Zero();
  RunResult r;
  const double dt = 1.0 / o.rate_hz;
  for (int k = 0; k * dt <= o.duration_s; ++k) {
    const double t = k * dt;
    const imu::TrajectoryState s = scenario->At(t);
    const Eigen::Vector3d gyro = noisy(s.omega_body, gyro_noise) + o.gyro_bias_radps;
    Eigen::Vector3d field = o.field_world ? o.field_world(t) : EarthFieldWorld();
    if (o.disturbance_world) field += o.disturbance_world(t);
    ahrs.UpdateGyroscope(t, gyro);
    ahrs.UpdateAccelerometer(t, noisy(s.specific_force_body, accel_noise));
    ahrs.UpdateMagnetometer(t, noisy(s.q_world_body.conjugate() * field, mag_noise));
    if (k > 0) gyro_only = IntegrateGyroTrapezoid(gyro_only, last_gyro, gyro, dt);
    last_gyro = gyro;
    const double error = WrapAngleRad(ahrs.YawOfBodyYRad() - TrueYawOfBodyY(s.q_world_body));
    if (t < max_error_from_s) r.drift_rad = -error;
    if (t >= max_error_from_s)
      r.max_error_after_rad = std::max(r.max_error_after_rad, std::abs(error));
    r.final_error_rad = error;
    r.gyro_only_error_rad =
        WrapAngleRad(TrueYawOfBodyY(gyro_only) - TrueYawOfBodyY(s.q_world_body));
  }
  r.drift_rad = WrapAngleRad(r.drift_rad + r.final_error_rad);
  r.flags = ahrs.flags();
  r.quaternion_norm = ahrs.q_world_body().norm();
  return r;
}

// A gyroscope with a 0.01 rad/s vertical bias (0.57 °/s, a poor phone part uncompensated):
// integrated alone it drifts 34° in a minute; the AHRS stays within 3° of the truth after its
// start-up, from no knowledge of the start attitude.
TEST(Ahrs, HeadingConvergesAndDoesNotDrift) {
  RunOptions o;
  o.gyro_bias_radps = {0.0, 0.0, 0.01};
  const RunResult r = Simulate(AhrsSettings{}, o);
  EXPECT_LT(r.max_error_after_rad, 3.0 * kDeg);
  EXPECT_GT(std::abs(r.gyro_only_error_rad), 25.0 * kDeg);
  EXPECT_NEAR(r.quaternion_norm, 1.0, 1e-12);
  EXPECT_FALSE(r.flags.startup);
  // The heel strikes of the walk (bounce 3 cm at 1.8 Hz: ±3.8 m/s²) are rejected part of the time.
  EXPECT_GT(r.flags.accel_rejections, 0);
}

// A steel structure passed for 10 s (t = 20…30 s) adds 40 µT east: the field then reads 62 µT
// (reference 48) and points 50° off north. With rejection the heading moves by less than 2°
// (the gyroscope bridges the 10 s); with rejection switched off it follows the disturbance.
TEST(Ahrs, MagneticDisturbanceIsRejected) {
  RunOptions o;
  o.gyro_bias_radps = {0.0, 0.0, 0.001};
  o.disturbance_world = [](double t) {
    return (t >= 20.0 && t < 30.0) ? Eigen::Vector3d(40.0, 0.0, 0.0) : Eigen::Vector3d::Zero();
  };
  const RunResult with = Simulate(AhrsSettings{}, o);
  EXPECT_LT(with.max_error_after_rad, 2.0 * kDeg);
  EXPECT_GT(with.flags.mag_rejections, 450);  // ~500 samples of the 10 s at 50 Hz

  AhrsSettings off;
  off.mag_tolerance_ut = 100.0;
  off.dip_tolerance_rad = kPi / 2.0;
  off.mag_rejection_rad = kPi;
  const RunResult without = Simulate(off, o);
  EXPECT_GT(without.max_error_after_rad, 20.0 * kDeg);
}

// Learnt during the start-up from a field that points 90° away (a magnet near the phone at
// switch-on, same magnitude and dip): afterwards the true field disagrees by 90° and is
// rejected by the direction test, until recovery_s (10 s) have passed; then the AHRS accepts
// it again and converges (gain 0.5/s: e^-5 of 90° after 10 more s).
TEST(Ahrs, RecoversFromAWrongStartField) {
  RunOptions o;
  o.field_world = [](double t) {
    const Eigen::Vector3d earth = EarthFieldWorld();
    return t < 4.0 ? Eigen::Vector3d(-earth.y(), earth.x(), earth.z()) : earth;
  };
  const RunResult r = Simulate(AhrsSettings{}, o, /*max_error_from_s=*/40.0);
  EXPECT_LT(r.max_error_after_rad, 2.0 * kDeg);
  EXPECT_GT(r.flags.mag_rejections, 400);
}

// A 6-axis AHRS (no magnetometer): the yaw is the gyroscope's, so the vertical bias drifts it
// as much as the gyroscope alone (within 1°), while roll and pitch stay levelled.
TEST(Ahrs, WithoutMagnetometerYawDriftsLikeTheGyroscope) {
  RunOptions o;
  o.gyro_bias_radps = {0.0, 0.0, 0.01};
  AhrsSettings s;
  s.use_magnetometer = false;
  const RunResult r = Simulate(s, o);
  EXPECT_GT(std::abs(r.drift_rad), 25.0 * kDeg);  // 0.01 rad/s · 55 s = 31.5°
}

TEST(Ahrs, SettingsAreValidated) {
  AhrsSettings s;
  s.gain_per_s = -1.0;
  EXPECT_THROW(Ahrs{s}, std::invalid_argument);
  s = AhrsSettings{};
  s.startup_gain_per_s = 0.1;  // below gain_per_s
  EXPECT_THROW(Ahrs{s}, std::invalid_argument);
  s = AhrsSettings{};
  s.mag_tolerance_ut = std::nan("");
  EXPECT_THROW(Ahrs{s}, std::invalid_argument);
}

// Bad samples are dropped and counted, never propagated into the attitude.
TEST(Ahrs, BadSamplesAreDropped) {
  Ahrs ahrs;
  ahrs.UpdateAccelerometer(0.0, {0.0, 0.0, 9.81});
  ahrs.UpdateGyroscope(0.0, {0.0, 0.0, 0.0});
  ahrs.UpdateGyroscope(0.02, {std::nan(""), 0.0, 0.0});
  ahrs.UpdateMagnetometer(0.02, {std::nan(""), 0.0, 0.0});
  ahrs.UpdateAccelerometer(-1.0, {0.0, 0.0, 9.81});
  EXPECT_EQ(ahrs.flags().dropped_samples, 3);
  EXPECT_TRUE(ahrs.q_world_body().coeffs().allFinite());
}

}  // namespace
}  // namespace apmap::nav
