#include "nav_options.h"

#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "apmap/formats/logs/log_reader.h"
#include "cli_common.h"
#include "cli_limits.h"

namespace apmap::cli {

void NavOptions::Add(CLI::App& cmd) {
  cmd.add_flag("--thesis", thesis,
               "Use the thesis design exactly (gyro-only quaternion heading, no tilt "
               "correction, step detector without interval/gate options)");
  auto* constant =
      cmd.add_option("--step-length", step_length_m,
                     "Constant step length in metres (default 0.7; --thesis: 0.9, thesis §8.1)")
          ->check(CLI::Range(0.1, 3.0));
  cmd.add_option("--weinberg", weinberg_k,
                 "Weinberg step length K·(a_max − a_min)^¼ with this K instead of a constant")
      ->check(CLI::Range(0.01, 5.0))
      ->excludes(constant);
  cmd.add_option("--cutoff", cutoff_hz, "Step-detector low-pass cut-off, Hz (default 2)")
      ->check(CLI::Range(0.2, 9.9));
  cmd.add_option("--threshold", threshold,
                 "Step-detector derivative threshold T, (m/s²)/s (default: see docs/steps.md)")
      ->check(InRange(0.01, 1000.0, "m/s^3"));
  cmd.add_option("--heading-source", heading_source,
                 "Heading from: gyro (integrated gyroscope, default), ahrs (gyroscope + "
                 "accelerometer + magnetometer with disturbance rejection), rotation-vector "
                 "(Android's, when the log has it); see docs/navigation.md")
      ->check(CLI::IsMember({"gyro", "ahrs", "rotation-vector"}));
  cmd.add_option("--map-rotation-deg", map_rotation_deg,
                 "Absolute heading (ahrs / rotation-vector): the map's north is this many degrees "
                 "counter-clockwise from magnetic north; the start heading is then not used")
      ->check(InRange(-360.0, 360.0, "deg"));
  cmd.add_flag("--absolute-start", absolute_start,
               "With an absolute heading: take only the start heading from it, then the gyroscope");
}

nav::NavigatorSettings NavOptions::Settings() const {
  nav::NavigatorSettings s = thesis ? nav::NavigatorSettings::Thesis() : nav::NavigatorSettings{};
  if (step_length_m) {
    s.tracker.step_length.model = nav::StepLengthSettings::Model::kConstant;
    s.tracker.step_length.constant_m = *step_length_m;
  }
  if (weinberg_k) {
    s.tracker.step_length.model = nav::StepLengthSettings::Model::kWeinberg;
    s.tracker.step_length.weinberg_k = *weinberg_k;
  }
  if (heading_source == "gyro") s.tracker.orientation.heading_source = nav::HeadingSource::kGyro;
  if (heading_source == "ahrs") s.tracker.orientation.heading_source = nav::HeadingSource::kAhrs;
  if (heading_source == "rotation-vector") {
    s.tracker.orientation.heading_source = nav::HeadingSource::kRotationVector;
  }
  if (absolute_start && !map_rotation_deg && !absolute_allowed_without_rotation) {
    throw CommandError("--absolute-start needs --map-rotation-deg", 2);
  }
  if (map_rotation_deg) {
    if (s.tracker.orientation.heading_source == nav::HeadingSource::kGyro) {
      throw CommandError("--map-rotation-deg needs --heading-source ahrs or rotation-vector", 2);
    }
    s.tracker.orientation.heading_reference =
        absolute_start ? nav::HeadingReference::kAbsoluteStart : nav::HeadingReference::kAbsolute;
    s.tracker.orientation.local_rotation_rad = *map_rotation_deg * 3.14159265358979323846 / 180.0;
  }
  if (cutoff_hz) s.step_detector.cutoff_hz = *cutoff_hz;
  if (threshold) s.step_detector.threshold_mps3 = *threshold;
  try {
    s.Validate();
  } catch (const std::invalid_argument& e) {
    throw CommandError(std::string("bad navigation option: ") + e.what(), 2);
  }
  return s;
}

formats::SensorLog LoadLog(const std::string& path) {
  formats::SensorLog log = formats::ReadSensorLog(std::filesystem::path(path));
  if (log.accel.empty()) throw CommandError(path + ": the log has no accelerometer samples");
  return log;
}

nav::RecordedStreams Streams(const formats::SensorLog& log) {
  return {log.accel, log.gyro, log.mag, log.rotation_vector, log.wifi};
}

void RequireHeadingInput(const formats::SensorLog& log, const nav::NavigatorSettings& settings) {
  if (settings.tracker.orientation.heading_source == nav::HeadingSource::kRotationVector &&
      log.rotation_vector.empty()) {
    throw CommandError(log.source +
                       ": --heading-source rotation-vector, but the log has no rotation vector");
  }
}

void PrintSkipped(const formats::ParseReport& report) {
  if (report.skipped.empty()) return;
  std::cerr << "skipped:";
  for (const auto& [what, count] : report.skipped) std::cerr << ' ' << what << '=' << count;
  std::cerr << '\n';
}

}  // namespace apmap::cli
