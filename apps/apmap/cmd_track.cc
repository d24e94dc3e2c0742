// apmap track | steps: pedestrian dead reckoning and step counting on recorded phone logs
// (thesis chapters 6-8, measurement vectors of §10.1.1). eval-track: cmd_eval_track.cc.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apmap/core/units.h"
#include "apmap/formats/track/geojson.h"
#include "apmap/formats/track/measurement_file.h"
#include "apmap/formats/track/step_events_csv.h"
#include "apmap/formats/track/trajectory_csv.h"
#include "apmap/nav/replay.h"
#include "cli_common.h"
#include "cli_limits.h"
#include "commands.h"
#include "nav_options.h"
#include "track_survey.h"

namespace apmap::cli {
namespace {

nlohmann::json SkippedJson(const formats::ParseReport& report) {
  nlohmann::json skipped = nlohmann::json::object();
  for (const auto& [what, count] : report.skipped) skipped[what] = count;
  return skipped;
}

// How the start position and heading were chosen (thesis §8.2: both must be known).
struct StartChoice {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;
  std::string position_source;
  std::string heading_source;
};

StartChoice ChooseStart(const formats::SensorLog& log, const std::vector<double>& given_xy,
                        const std::optional<double>& given_heading_deg) {
  StartChoice start;
  const nav::StartPose truth_pose = nav::StartPoseFromTruth(log.truth);
  if (!given_xy.empty()) {
    start.position_m = {given_xy[0], given_xy[1]};
    start.position_source = "given";
  } else if (!log.truth.empty()) {
    start.position_m = truth_pose.position_m;
    start.position_source = "the log's first ground-truth point";
  } else {
    start.position_source = "default (0, 0): the log has no ground truth";
  }
  if (given_heading_deg) {
    start.heading_rad = DegToRad(*given_heading_deg);
    start.heading_source = "given";
  } else if (truth_pose.usable) {
    start.heading_rad = truth_pose.heading_rad;
    start.heading_source = "the direction to the second ground-truth point";
  } else {
    start.heading_source = "default (north): the log has no two ground-truth points";
  }
  return start;
}

nav::ReplayResult Replay(const formats::SensorLog& log, nav::NavigatorSettings settings,
                         const StartChoice& start) {
  settings.tracker.start_position_m = start.position_m;
  settings.tracker.start_heading_rad = start.heading_rad;
  return nav::ReplayNavigator(settings, log.accel, log.gyro, log.mag, log.wifi,
                              log.rotation_vector);
}

// ---------------------------------------------------------------------------------- track
struct TrackOptions {
  std::string log;
  std::vector<double> start;
  std::optional<double> heading_deg;
  std::string out_dir;
  std::string device;
  std::optional<int> floor;
  bool json = false;
  bool pin_waypoints = false;
  std::string floor_map;
  NavOptions nav;
};

void RunTrack(const TrackOptions& o) {
  const nav::NavigatorSettings settings = o.nav.Settings();
  const SurveyMode survey = PrepareSurveyMode(o.pin_waypoints, o.floor_map);  // fails fast
  RequireInputFile(o.log);
  const formats::SensorLog log = LoadLog(o.log);
  RequireHeadingInput(log, settings);
  CheckSurveyLog(survey, o.log, log);
  const StartChoice start = ChooseStart(log, o.start, o.heading_deg);
  nav::ReplayResult run = Replay(log, settings, start);
  const Eigen::Vector2d start_xy = ApplySurveyMode(
      survey, log, settings.tracker.error_model,
      {start.position_m.x(), start.position_m.y(), start.heading_rad, o.floor.value_or(0)}, run);

  // Measurement file conventions: Unix time when the log has it, device and floor filled in.
  std::string device = o.device;
  if (device.empty() && log.metadata.count("phone") != 0) device = log.metadata.at("phone");
  const double t_offset_s = log.HasAbsoluteTime() ? log.t0_unix_s : 0.0;
  for (auto& m : run.measurements) {
    m.t_s += t_offset_s;
    m.device = device;
    if (o.floor) {
      m.floor = *o.floor;
      m.has_floor = true;
    }
  }
  std::vector<formats::TrajectoryRow> rows;
  rows.push_back({run.trajectory.front().t_s + t_offset_s, start_xy.x(), start_xy.y(),
                  start.heading_rad, 0.0, 0});
  std::vector<formats::StepEventRow> step_rows;
  for (std::size_t k = 0; k < run.steps.size(); ++k) {
    const auto& p = run.steps[k];
    rows.push_back({p.t_s + t_offset_s, p.position_m.x(), p.position_m.y(), p.heading_rad,
                    p.error_m, static_cast<long>(p.step_index)});
    step_rows.push_back({p.t_s + t_offset_s, run.step_accel_index[k]});
  }
  std::vector<TruthPoint> truth = log.truth;
  for (auto& p : truth) p.t_s += t_offset_s;

  const std::filesystem::path dir =
      o.out_dir.empty() ? std::filesystem::path(o.log).stem().string() + ".track" : o.out_dir;
  std::filesystem::create_directories(dir);
  const auto trajectory_csv = dir / "trajectory.csv";
  const auto steps_csv = dir / "steps.csv";
  const auto geojson = dir / "trajectory.geojson";
  const auto measurements_csv = dir / "measurements.csv";
  RefuseToOverwriteInputs({.inputs = {o.log, o.floor_map},
                           .outputs = {trajectory_csv.string(), steps_csv.string(),
                                       geojson.string(), measurements_csv.string()}});
  formats::WriteTrajectoryCsv(trajectory_csv, rows);
  formats::WriteStepEventsCsv(steps_csv, step_rows);
  // A geo-referenced log (IPIN: POSI latitude/longitude) gets WGS84 GeoJSON about its origin.
  formats::GeoJsonOptions geo;
  if (log.HasOrigin()) {
    geo.origin_lat_deg = log.origin_lat_deg;
    geo.origin_lon_deg = log.origin_lon_deg;
  }
  formats::WriteGeoJson(geojson, formats::TrackToGeoJson(rows, run.measurements, truth, geo));
  formats::WriteMeasurements(measurements_csv, run.measurements);

  const auto& last = rows.back();
  const double duration_s = log.accel.back().t_s - log.accel.front().t_s;
  if (o.json) {
    PrintJson({{"log", o.log},
               {"format", formats::ToString(log.format)},
               {"samples",
                {{"accel", log.accel.size()}, {"gyro", log.gyro.size()}, {"mag", log.mag.size()}}},
               {"wifi_scans", log.wifi.size()},
               {"skipped", SkippedJson(log.report)},
               {"duration_s", duration_s},
               {"steps", run.status.steps},
               {"path_length_m", run.status.path_length_m},
               {"start",
                {{"x_m", start.position_m.x()},
                 {"y_m", start.position_m.y()},
                 {"heading_deg", RadToDeg(start.heading_rad)},
                 {"position_source", start.position_source},
                 {"heading_source", start.heading_source}}},
               {"end",
                {{"x_m", last.x_m},
                 {"y_m", last.y_m},
                 {"heading_deg", RadToDeg(last.heading_rad)},
                 {"e_m", last.e_m}}},
               {"gyro_bias_found", run.status.gyro_bias_found},
               {"pinned_to_waypoints", o.pin_waypoints},
               {"matched_to_floor_plan", !o.floor_map.empty()},
               {"measurements", run.measurements.size()},
               {"wifi_repeats_skipped", run.status.repeated_observations},
               {"wifi_stale_dropped", run.status.stale_observations},
               {"files",
                {{"trajectory_csv", trajectory_csv.string()},
                 {"steps_csv", steps_csv.string()},
                 {"geojson", geojson.string()},
                 {"measurements_csv", measurements_csv.string()}}}});
    return;
  }
  std::cout << fmt::format(
      "{} ({}): {:.1f} s, {} accel / {} gyro / {} mag samples, {} WiFi scans\n", o.log,
      formats::ToString(log.format), duration_s, log.accel.size(), log.gyro.size(), log.mag.size(),
      log.wifi.size());
  std::cout << fmt::format("start ({:.2f}, {:.2f}) m from {}; heading {:.1f}° from {}\n",
                           start.position_m.x(), start.position_m.y(), start.position_source,
                           RadToDeg(start.heading_rad), start.heading_source);
  std::cout << fmt::format(
      "gyro bias: {}\n",
      run.status.gyro_bias_found
          ? fmt::format("from a {:.1f} s still start", run.status.still_duration_s)
          : std::string("no still period at the start, none removed"));
  std::cout << fmt::format(
      "{} steps, {:.1f} m walked; end ({:.2f}, {:.2f}) m, heading {:.1f}°, "
      "e = {:.2f} m\n",
      run.status.steps, run.status.path_length_m, last.x_m, last.y_m, RadToDeg(last.heading_rad),
      last.e_m);
  std::cout << fmt::format(
      "{} measurements (scan × AP); {} cached repeats of earlier sightings skipped, {} stale "
      "sightings dropped\n",
      run.measurements.size(), run.status.repeated_observations, run.status.stale_observations);
  std::cout << "wrote " << trajectory_csv.string() << ", " << steps_csv.string() << ", "
            << geojson.string() << ", " << measurements_csv.string() << '\n';
  PrintSkipped(log.report);
}

// ---------------------------------------------------------------------------------- steps
struct StepsOptions {
  std::vector<std::string> logs;
  bool json = false;
  NavOptions nav;
};

void RunSteps(const StepsOptions& o) {
  const nav::NavigatorSettings settings = o.nav.Settings();
  RequireInputFiles(o.logs);
  nlohmann::json walks = nlohmann::json::array();
  std::vector<std::string> lines;  // printed after the progress bar is gone
  ProgressBar progress("steps", static_cast<double>(o.logs.size()));
  for (std::size_t i = 0; i < o.logs.size(); ++i) {
    progress.Update(static_cast<double>(i));
    const std::string& path = o.logs[i];
    const formats::SensorLog log = LoadLog(path);
    nav::StepDetector detector(settings.step_detector);
    for (const auto& sample : log.accel) detector.Update(sample.t_s, sample.value);
    nlohmann::json walk = {{"log", path}, {"steps", detector.step_count()}};
    std::string line = fmt::format("{}: {} steps", path, detector.step_count());
    if (!log.step_truth.empty()) {
      const auto& truth = log.step_truth.back();
      const double error_pct =
          truth.steps_ground_truth > 0
              ? 100.0 * static_cast<double>(detector.step_count() - truth.steps_ground_truth) /
                    static_cast<double>(truth.steps_ground_truth)
              : 0.0;
      walk["ground_truth"] = truth.steps_ground_truth;
      walk["error_pct"] = error_pct;
      walk["reference_algorithm"] = truth.steps_reference_algorithm;
      line += fmt::format(" (ground truth {}, error {:+.2f} %; data set's algorithm {})",
                          truth.steps_ground_truth, error_pct, truth.steps_reference_algorithm);
    }
    walks.push_back(walk);
    lines.push_back(line);
  }
  progress.Finish();
  if (o.json) {
    PrintJson({{"walks", walks}});
  } else {
    for (const auto& line : lines) std::cout << line << '\n';
  }
}

}  // namespace

void RegisterTrackCommands(CLI::App& app) {
  {
    auto o = std::make_shared<TrackOptions>();
    CLI::App* cmd = app.add_subcommand(
        "track", "Dead-reckon a phone log: trajectory, step events and the measurement file");
    cmd->add_option("LOG", o->log,
                    "Phone log (MS ILC path file, IPIN logfile, Oxford CSV, native CSV)")
        ->required()
        ->check(CLI::ExistingPath);
    cmd->add_option(
           "--start", o->start,
           "Start position X,Y in local metres (default: the log's first ground-truth point)")
        ->delimiter(',')
        ->expected(2)
        ->check(InRange(-1e7, 1e7, "m"));
    cmd->add_option("--heading", o->heading_deg,
                    "Start heading in degrees, counter-clockwise from local north (default: "
                    "towards the second ground-truth point)")
        ->check(InRange(-360.0, 360.0, "deg"));
    cmd->add_option("-o,--output-dir", o->out_dir, "Output folder (default: <log name>.track)");
    cmd->add_option("--device", o->device,
                    "Device name for the measurement file (default: the log's phone model)");
    cmd->add_option("--floor", o->floor, "Floor number for the measurement file")
        ->check(InRange(-1000, 1000));
    cmd->add_flag("--json", o->json, "Print one JSON document instead of the summary");
    cmd->add_flag("--pin-waypoints", o->pin_waypoints,
                  "Survey mode: correct the path to pass through the log's ground-truth points "
                  "(e then grows with the distance from the nearest one)");
    cmd->add_option("--floor-map", o->floor_map,
                    "Survey mode without waypoints: keep the path inside this floor plan's walls "
                    "(PDR + walls particle filter; e from its 95 % radius; docs/position.md)")
        ->check(CLI::ExistingPath);
    o->nav.Add(*cmd);
    cmd->callback([o] { RunTrack(*o); });
  }
  {
    auto o = std::make_shared<StepsOptions>();
    CLI::App* cmd = app.add_subcommand(
        "steps", "Count steps in phone logs (with the error when the log has ground truth)");
    cmd->add_option("LOG", o->logs, "Phone logs")->required()->check(CLI::ExistingPath);
    cmd->add_flag("--json", o->json, "Print one JSON document");
    o->nav.Add(*cmd);
    cmd->callback([o] { RunSteps(*o); });
  }
}

}  // namespace apmap::cli
