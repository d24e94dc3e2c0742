// Navigation options shared by `apmap track`, `steps` and `eval-track` (thesis chapters 6-8),
// and reading the phone log they all start from.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "apmap/formats/logs/sensor_log.h"
#include "apmap/nav/navigator.h"
#include "apmap/nav/replay.h"

namespace apmap::cli {

struct NavOptions {
  bool thesis = false;
  std::optional<double> step_length_m;
  std::optional<double> weinberg_k;
  std::optional<double> cutoff_hz;
  std::optional<double> threshold;
  std::string heading_source;                      // gyro | ahrs | rotation-vector (empty: default)
  std::optional<double> map_rotation_deg;          // absolute heading with this θ
  bool absolute_start = false;                     // ... only for the start heading
  bool absolute_allowed_without_rotation = false;  // eval-track estimates θ itself

  void Add(CLI::App& cmd);
  // The settings these options select; CommandError (exit 2) when they are inconsistent.
  nav::NavigatorSettings Settings() const;
};

// The log at path; CommandError when it has no accelerometer samples.
formats::SensorLog LoadLog(const std::string& path);

// The log's streams as the replay reads them (views into log).
nav::RecordedStreams Streams(const formats::SensorLog& log);

// CommandError (exit 1) when settings need a stream the log lacks (the rotation vector).
void RequireHeadingInput(const formats::SensorLog& log, const nav::NavigatorSettings& settings);

// "skipped: what=count ..." on stderr (nothing when nothing was skipped), and as JSON.
void PrintSkipped(const formats::ParseReport& report);

}  // namespace apmap::cli
