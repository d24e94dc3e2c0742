// apmap calibrate idle | rotation: static IMU calibration (thesis §3.2; docs/imu.md). The work
// is in imu/calibration.h and imu/still_window.h; here: options and output.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apmap/core/units.h"
#include "apmap/formats/logs/log_reader.h"
#include "apmap/imu/calibration.h"
#include "apmap/imu/still_window.h"
#include "cli_common.h"
#include "cli_limits.h"
#include "commands.h"

namespace apmap::cli {
namespace {

using nlohmann::json;

formats::SensorLog ReadLog(const std::string& path) {
  return formats::ReadSensorLog(std::filesystem::path(path));
}

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

void RunCalibrateIdle(const std::vector<std::string>& logs, double g, bool as_json) {
  RequireInputFiles(logs);
  json doc = json::array();
  for (const std::string& path : logs) {
    const formats::SensorLog log = ReadLog(path);
    json entry{{"log", path}};
    if (!as_json) std::cout << path << "\n";
    for (const std::string sensor : {"accel", "gyro"}) {
      const auto& samples = sensor == "accel" ? log.accel : log.gyro;
      if (samples.size() < 2) continue;
      const imu::IdleStatistics s = imu::ComputeIdleStatistics(samples, g);
      json j{{"samples", s.samples},
             {"duration_s", s.duration_s},
             {"mean", Vec(s.mean)},
             {"std", Vec(s.std)}};
      if (sensor == "accel") {
        j["gravity_axis"] = std::string(1, "xyz"[s.gravity_axis]);
        j["scale_factor"] = s.gravity_scale;
      } else {
        j["bias_rad_s"] = Vec(s.mean);
      }
      entry[sensor] = j;
      if (!as_json) {
        const double rate = s.duration_s > 0 ? double(s.samples - 1) / s.duration_s : 0.0;
        std::cout << fmt::format("  {}: {} samples, {:.1f} s ({:.1f} Hz mean)\n", sensor, s.samples,
                                 s.duration_s, rate);
        const std::string u = sensor == "accel" ? "m/s^2" : "deg/s";
        const double k = sensor == "accel" ? 1.0 : RadToDeg(1.0);
        for (int a = 0; a < 3; ++a) {
          std::cout << fmt::format("    {} mean {:>10.4f} {}  std {:.4f}\n", "xyz"[a],
                                   s.mean[a] * k, u, s.std[a] * k);
        }
        if (sensor == "accel") {
          std::cout << fmt::format(
              "    axis {} along gravity: scale factor K = |mean|/g = {:.4f} "
              "(g = {} m/s^2)\n",
              "xyz"[s.gravity_axis], s.gravity_scale, g);
        } else {
          std::cout << "    constant bias = mean (thesis Table 3.5)\n";
        }
      }
    }
    if (!entry.contains("accel") && !entry.contains("gyro")) {
      throw CommandError(path + ": no accelerometer or gyroscope samples");
    }
    doc.push_back(entry);
  }
  if (as_json) PrintJson(doc);
}

void RunCalibrateRotation(const std::string& path, double angle_deg, double still_s, bool as_json) {
  RequireInputFile(path);
  const formats::SensorLog log = ReadLog(path);
  if (log.gyro.size() < 2) throw CommandError(path + ": fewer than 2 gyroscope samples");
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  if (still_s > 0.0) {
    const std::span<const Vec3Sample> still = imu::StillWindow(log.gyro, still_s);
    if (still.size() < 2) throw CommandError(path + ": no samples in the --still-s window");
    bias = imu::ComputeIdleStatistics(still, kStandardGravity).mean;
  }
  const imu::RotationCalibration r = imu::CalibrateRotation(log.gyro, bias, DegToRad(angle_deg));
  if (as_json) {
    PrintJson({{"log", path},
               {"axis", std::string(1, "xyz"[r.axis])},
               {"bias_rad_s", Vec(bias)},
               {"net_angle_deg", Vec(r.net_angle_rad * RadToDeg(1.0))},
               {"absolute_angle_deg", Vec(r.absolute_angle_rad * RadToDeg(1.0))},
               {"commanded_deg", angle_deg},
               {"scale_factor", r.scale_factor}});
    return;
  }
  std::cout << fmt::format("{}: rotation about {} (bias removed: {:.4f} {:.4f} {:.4f} deg/s)\n",
                           path, "xyz"[r.axis], RadToDeg(bias.x()), RadToDeg(bias.y()),
                           RadToDeg(bias.z()));
  for (int a = 0; a < 3; ++a) {
    std::cout << fmt::format("  {} net {:>10.1f} deg  absolute {:>10.1f} deg\n", "xyz"[a],
                             RadToDeg(r.net_angle_rad[a]), RadToDeg(r.absolute_angle_rad[a]));
  }
  std::cout << fmt::format("  scale factor K = {:.1f} / {:.1f} = {:.4f}\n",
                           RadToDeg(r.absolute_angle_rad[r.axis]), angle_deg, r.scale_factor);
}

}  // namespace

void RegisterCalibrateCommands(CLI::App& app) {
  CLI::App* calibrate = app.add_subcommand("calibrate", "Static IMU calibration (thesis §3.2)");
  calibrate->require_subcommand(1);
  auto idle_logs = std::make_shared<std::vector<std::string>>();
  auto idle_g = std::make_shared<double>(9.81);
  auto idle_json = std::make_shared<bool>(false);
  CLI::App* idle = calibrate->add_subcommand(
      "idle", "per-axis mean/std of still logs, accelerometer scale factor, gyroscope bias");
  idle->add_option("logs", *idle_logs, "phone logs (any format of `apmap track`)")->required();
  idle->add_option("--g", *idle_g, "gravity (m/s^2) for K = mean/g (thesis: 9.81)")
      ->check(InRange(0.1, 100.0, "m/s^2"));
  idle->add_flag("--json", *idle_json, "print one JSON document");
  idle->callback([=] { RunCalibrateIdle(*idle_logs, *idle_g, *idle_json); });

  struct RotationArgs {
    std::string log;
    double angle_deg = 0.0, still_s = 0.0;
    bool json = false;
  };
  auto rot = std::make_shared<RotationArgs>();
  CLI::App* rotation = calibrate->add_subcommand(
      "rotation", "gyroscope scale factor: accumulated angle / commanded angle (§3.2.3)");
  rotation->add_option("log", rot->log, "phone log of the rotation test")->required();
  rotation->add_option("--angle", rot->angle_deg, "total commanded rotation (deg)")
      ->required()
      ->check(InRange(1.0, 1e6, "deg"));
  rotation
      ->add_option("--still-s", rot->still_s,
                   "take the gyroscope bias from the first S seconds (still)")
      ->check(InRange(0.0, 1e6, "s"));
  rotation->add_flag("--json", rot->json, "print one JSON document");
  rotation->callback(
      [rot] { RunCalibrateRotation(rot->log, rot->angle_deg, rot->still_s, rot->json); });
}

}  // namespace apmap::cli
