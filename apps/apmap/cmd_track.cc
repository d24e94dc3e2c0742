// apmap track | steps | eval-track: pedestrian dead reckoning on recorded phone logs
// (thesis chapters 6-8, measurement vectors of §10.1.1).
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apmap/core/statistics.h"
#include "apmap/core/units.h"
#include "apmap/formats/geojson.h"
#include "apmap/formats/log_reader.h"
#include "apmap/formats/measurement_file.h"
#include "apmap/formats/plot.h"
#include "apmap/formats/step_events_csv.h"
#include "apmap/formats/trajectory_csv.h"
#include "apmap/nav/replay.h"
#include "apmap/nav/trajectory_evaluation.h"
#include "cli_common.h"
#include "commands.h"

namespace apmap::cli {
namespace {

// Navigation options shared by the three commands.
struct NavOptions {
  bool thesis = false;
  std::optional<double> step_length_m;
  std::optional<double> weinberg_k;
  std::optional<double> cutoff_hz;
  std::optional<double> threshold;

  void Add(CLI::App& cmd) {
    cmd.add_flag("--thesis", thesis,
                 "Use the thesis design exactly (gyro-only quaternion heading, no tilt "
                 "correction, step detector without interval/gate options)");
    auto* constant = cmd.add_option("--step-length", step_length_m,
                                    "Constant step length in metres (default 0.9, thesis §6.5)")
                         ->check(CLI::Range(0.1, 3.0));
    cmd.add_option("--weinberg", weinberg_k,
                   "Weinberg step length K·(a_max − a_min)^¼ with this K instead of a constant")
        ->check(CLI::Range(0.01, 5.0))
        ->excludes(constant);
    cmd.add_option("--cutoff", cutoff_hz, "Step-detector low-pass cut-off, Hz (default 2)")
        ->check(CLI::Range(0.2, 9.9));
    cmd.add_option("--threshold", threshold,
                   "Step-detector derivative threshold T, (m/s²)/s (default: see docs/steps.md)");
  }

  nav::NavigatorSettings Settings() const {
    nav::NavigatorSettings s = thesis ? nav::NavigatorSettings::Thesis() : nav::NavigatorSettings{};
    if (step_length_m) {
      s.tracker.step_length.model = nav::StepLengthSettings::Model::kConstant;
      s.tracker.step_length.constant_m = *step_length_m;
    }
    if (weinberg_k) {
      s.tracker.step_length.model = nav::StepLengthSettings::Model::kWeinberg;
      s.tracker.step_length.weinberg_k = *weinberg_k;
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
};

formats::SensorLog LoadLog(const std::string& path) {
  formats::SensorLog log = formats::ReadSensorLog(std::filesystem::path(path));
  if (log.accel.empty()) throw CommandError(path + ": the log has no accelerometer samples");
  return log;
}

nlohmann::json SkippedJson(const formats::ParseReport& report) {
  nlohmann::json skipped = nlohmann::json::object();
  for (const auto& [what, count] : report.skipped) skipped[what] = count;
  return skipped;
}

void PrintSkipped(const formats::ParseReport& report) {
  if (report.skipped.empty()) return;
  std::cerr << "skipped:";
  for (const auto& [what, count] : report.skipped) std::cerr << ' ' << what << '=' << count;
  std::cerr << '\n';
}

std::vector<nav::TimedPosition> ToTimed(const std::vector<TruthPoint>& truth) {
  std::vector<nav::TimedPosition> out;
  out.reserve(truth.size());
  for (const auto& p : truth) out.push_back({p.t_s, p.x_m, p.y_m});
  return out;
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
  return nav::ReplayNavigator(settings, log.accel, log.gyro, log.mag, log.wifi);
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
  NavOptions nav;
};

void RunTrack(const TrackOptions& o) {
  const nav::NavigatorSettings settings = o.nav.Settings();
  const formats::SensorLog log = LoadLog(o.log);
  const StartChoice start = ChooseStart(log, o.start, o.heading_deg);
  nav::ReplayResult run = Replay(log, settings, start);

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
  rows.push_back({run.trajectory.front().t_s + t_offset_s, start.position_m.x(),
                  start.position_m.y(), start.heading_rad, 0.0, 0});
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
  formats::WriteTrajectoryCsv(trajectory_csv, rows);
  formats::WriteStepEventsCsv(steps_csv, step_rows);
  // A geo-referenced log (IPIN: POSI latitude/longitude) gets WGS84 GeoJSON about its origin.
  formats::GeoJsonOptions geo;
  if (log.metadata.count("origin_lat_deg") != 0 && log.metadata.count("origin_lon_deg") != 0) {
    geo.origin_lat_deg = std::stod(log.metadata.at("origin_lat_deg"));
    geo.origin_lon_deg = std::stod(log.metadata.at("origin_lon_deg"));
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

// ----------------------------------------------------------------------------- eval-track
struct EvalOptions {
  std::vector<std::string> logs;
  std::string plot_dir;
  bool json = false;
  bool fit_step_length = false;
  NavOptions nav;
};

struct WalkResult {
  std::string log;
  nav::TrackEvaluation evaluation;
  std::vector<nav::TimedPosition> trajectory;
  std::vector<TruthPoint> truth;
};

std::vector<WalkResult> EvaluateAll(const std::vector<formats::SensorLog>& logs,
                                    const nav::NavigatorSettings& settings) {
  std::vector<WalkResult> results;
  for (const auto& log : logs) {
    const StartChoice start = ChooseStart(log, {}, std::nullopt);
    nav::ReplayResult run = Replay(log, settings, start);
    WalkResult r;
    r.log = log.source;
    r.evaluation = nav::EvaluateTrack(run.trajectory, ToTimed(log.truth));
    r.trajectory = std::move(run.trajectory);
    r.truth = log.truth;
    results.push_back(std::move(r));
  }
  return results;
}

std::vector<double> AllErrors(const std::vector<WalkResult>& results) {
  std::vector<double> errors;
  for (const auto& r : results) {
    for (const auto& e : r.evaluation.errors) errors.push_back(e.error_m);
  }
  return errors;
}

void RunEvalTrack(const EvalOptions& o) {
  nav::NavigatorSettings settings = o.nav.Settings();
  std::vector<formats::SensorLog> logs;
  {
    ProgressBar progress("reading", static_cast<double>(o.logs.size()));
    for (const auto& path : o.logs) {
      progress.Update(static_cast<double>(logs.size()));
      formats::SensorLog log = LoadLog(path);
      if (log.truth.size() < 2) {
        throw CommandError(path + ": needs at least two ground-truth points (waypoints / POSI)");
      }
      logs.push_back(std::move(log));
    }
  }
  // Optional: the one constant step length for all walks that minimises the median error
  // (golden-section search on [0.4, 1.2] m; a calibration, reported, not a default).
  std::optional<double> best_step_m;
  if (o.fit_step_length) {
    settings.tracker.step_length.model = nav::StepLengthSettings::Model::kConstant;
    ProgressBar progress("fitting step length", 22.0);  // 2 + 20 golden-section evaluations
    double evaluations = 0.0;
    const auto median_at = [&](double length_m) {
      progress.Update(evaluations++);
      settings.tracker.step_length.constant_m = length_m;
      return Quantile(AllErrors(EvaluateAll(logs, settings)), 0.5);
    };
    double lo = 0.4, hi = 1.2;
    const double g = (std::sqrt(5.0) - 1.0) / 2.0;
    double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    double fa = median_at(a), fb = median_at(b);
    for (int i = 0; i < 20; ++i) {
      if (fa < fb) {
        hi = b;
        b = a;
        fb = fa;
        a = hi - g * (hi - lo);
        fa = median_at(a);
      } else {
        lo = a;
        a = b;
        fa = fb;
        b = lo + g * (hi - lo);
        fb = median_at(b);
      }
    }
    best_step_m = 0.5 * (lo + hi);
    settings.tracker.step_length.constant_m = *best_step_m;
  }
  const std::vector<WalkResult> results = EvaluateAll(logs, settings);

  std::vector<nav::PositionErrorSample> samples;
  for (const auto& r : results)
    samples.insert(samples.end(), r.evaluation.errors.begin(), r.evaluation.errors.end());
  const std::vector<double> errors = AllErrors(results);
  const double median = Quantile(errors, 0.5);
  const double p90 = Quantile(errors, 0.9);
  const double max = errors.empty() ? 0.0 : *std::max_element(errors.begin(), errors.end());
  double sq = 0.0;
  for (const double e : errors) sq += e * e;
  const double ate = errors.empty() ? 0.0 : std::sqrt(sq / static_cast<double>(errors.size()));
  const nav::ErrorModelFit fit = nav::FitErrorModel(samples);
  const nav::ErrorModel thesis_model;

  std::vector<std::string> plots;
  if (!o.plot_dir.empty()) {
    std::filesystem::create_directories(o.plot_dir);
    for (const auto& r : results) {
      formats::PlotSpec spec;
      spec.title = std::filesystem::path(r.log).filename().string() +
                   fmt::format(": median error {:.2f} m", r.evaluation.median_m);
      spec.x_label = "x (m)";
      spec.y_label = "y (m)";
      spec.equal_axes = true;
      formats::PlotSeries est{"dead reckoning", {}, {}, "lines lw 2"};
      for (const auto& p : r.trajectory) {
        est.x.push_back(p.x_m);
        est.y.push_back(p.y_m);
      }
      formats::PlotSeries truth{"ground truth", {}, {}, "linespoints pt 7 ps 1"};
      for (const auto& p : r.truth) {
        truth.x.push_back(p.x_m);
        truth.y.push_back(p.y_m);
      }
      formats::PlotSeries links{"error at truth points", {}, {}, "lines dt 2"};
      // Link each truth point to its estimate (gnuplot breaks lines at blank rows: use NaN).
      for (const auto& e : r.evaluation.errors) {
        links.x.insert(links.x.end(), {e.truth_m.x(), e.estimate_m.x(), std::nan("")});
        links.y.insert(links.y.end(), {e.truth_m.y(), e.estimate_m.y(), std::nan("")});
      }
      spec.series = {est, truth, links};
      const auto png = std::filesystem::path(o.plot_dir) /
                       (std::filesystem::path(r.log).stem().string() + ".png");
      const formats::PlotResult plotted = formats::WritePlot(spec, png);
      if (plotted.written) {
        plots.push_back(png.string());
      } else {
        std::cerr << "apmap: warning: " << plotted.message << '\n';
      }
    }
  }

  if (o.json) {
    nlohmann::json walks = nlohmann::json::array();
    for (const auto& r : results) {
      walks.push_back({{"log", r.log},
                       {"points", r.evaluation.errors.size()},
                       {"mean_m", r.evaluation.mean_m},
                       {"median_m", r.evaluation.median_m},
                       {"p90_m", r.evaluation.p90_m},
                       {"max_m", r.evaluation.max_m},
                       {"ate_m", r.evaluation.ate_m},
                       {"rte_m", r.evaluation.rte_m}});
    }
    nlohmann::json doc = {{"walks", walks},
                          {"all",
                           {{"points", errors.size()},
                            {"median_m", median},
                            {"p90_m", p90},
                            {"max_m", max},
                            {"ate_m", ate}}},
                          {"error_model",
                           {{"usable", fit.summary.usable},
                            {"samples", fit.samples},
                            {"c", fit.model.c_m},
                            {"k1", fit.model.k1_mps},
                            {"k2", fit.model.k2},
                            {"residual_std_m", fit.summary.residual_std}}},
                          {"plots", plots}};
    if (best_step_m) doc["best_step_length_m"] = *best_step_m;
    PrintJson(doc);
    return;
  }
  std::cout << fmt::format("{:<40} {:>6} {:>8} {:>8} {:>8} {:>8} {:>8}\n", "walk", "points",
                           "median", "p90", "max", "ATE", "RTE");
  for (const auto& r : results) {
    std::cout << fmt::format("{:<40} {:>6} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f}\n",
                             std::filesystem::path(r.log).filename().string(),
                             r.evaluation.errors.size(), r.evaluation.median_m, r.evaluation.p90_m,
                             r.evaluation.max_m, r.evaluation.ate_m, r.evaluation.rte_m);
  }
  std::cout << fmt::format("{:<40} {:>6} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f}\n", "all (m)",
                           errors.size(), median, p90, max, ate);
  if (best_step_m) std::cout << fmt::format("best single step length: {:.3f} m\n", *best_step_m);
  std::cout << fmt::format("error model e(t, d) = c + k1·t + k2·d over {} points{}:\n", fit.samples,
                           fit.summary.usable ? "" : " (not usable: too few or degenerate points)");
  std::cout << fmt::format(
      "  fitted:  c = {:+.4f} m, k1 = {:.4f} m/s, k2 = {:.4f}  (residual {:.2f} m)\n",
      fit.model.c_m, fit.model.k1_mps, fit.model.k2, fit.summary.residual_std);
  std::cout << fmt::format("  thesis:  c = {:+.4f} m, k1 = {:.4f} m/s, k2 = {:.4f}  (eq. 8.4.1)\n",
                           thesis_model.c_m, thesis_model.k1_mps, thesis_model.k2);
  for (const auto& p : plots) std::cout << "wrote " << p << '\n';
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
        ->check(CLI::ExistingFile);
    cmd->add_option(
           "--start", o->start,
           "Start position X,Y in local metres (default: the log's first ground-truth point)")
        ->delimiter(',')
        ->expected(2);
    cmd->add_option("--heading", o->heading_deg,
                    "Start heading in degrees, counter-clockwise from local north (default: "
                    "towards the second ground-truth point)");
    cmd->add_option("-o,--output-dir", o->out_dir, "Output folder (default: <log name>.track)");
    cmd->add_option("--device", o->device,
                    "Device name for the measurement file (default: the log's phone model)");
    cmd->add_option("--floor", o->floor, "Floor number for the measurement file");
    cmd->add_flag("--json", o->json, "Print one JSON document instead of the summary");
    o->nav.Add(*cmd);
    cmd->callback([o] { RunTrack(*o); });
  }
  {
    auto o = std::make_shared<StepsOptions>();
    CLI::App* cmd = app.add_subcommand(
        "steps", "Count steps in phone logs (with the error when the log has ground truth)");
    cmd->add_option("LOG", o->logs, "Phone logs")->required()->check(CLI::ExistingFile);
    cmd->add_flag("--json", o->json, "Print one JSON document");
    o->nav.Add(*cmd);
    cmd->callback([o] { RunSteps(*o); });
  }
  {
    auto o = std::make_shared<EvalOptions>();
    CLI::App* cmd = app.add_subcommand(
        "eval-track",
        "Compare dead reckoning with the logs' ground truth; fit the error model e(t, d)");
    cmd->add_option("LOG", o->logs, "Phone logs with ground truth (waypoints / POSI)")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--plot", o->plot_dir,
                    "Write one PNG per walk (trajectory vs ground truth) here");
    cmd->add_flag("--fit-step-length", o->fit_step_length,
                  "Also find the single constant step length that minimises the median error");
    cmd->add_flag("--json", o->json, "Print one JSON document");
    o->nav.Add(*cmd);
    cmd->callback([o] { RunEvalTrack(*o); });
  }
}

}  // namespace apmap::cli
