// apmap eval-track: dead reckoning of phone logs against their ground truth, the pooled error
// and the error model e(t, d) (thesis §8.4). The work is in nav/walk_evaluation.h and
// nav/step_length_fit.h; here: reading, plotting and printing.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apmap/formats/plots/plot.h"
#include "apmap/nav/map_rotation.h"
#include "apmap/nav/step_length_calibration.h"
#include "apmap/nav/step_length_fit.h"
#include "apmap/nav/walk_evaluation.h"
#include "cli_common.h"
#include "commands.h"
#include "nav_options.h"

namespace apmap::cli {
namespace {

namespace fs = std::filesystem;

struct EvalOptions {
  std::vector<std::string> logs;
  std::string plot_dir;
  bool json = false;
  bool fit_step_length = false;
  bool absolute_heading = false;
  bool fitted_step_length = false;
  NavOptions nav;
};

std::vector<nav::RecordedWalk> ReadWalks(const std::vector<std::string>& paths,
                                         const nav::NavigatorSettings& settings) {
  std::vector<nav::RecordedWalk> walks;
  ProgressBar progress("reading", static_cast<double>(paths.size()));
  for (const auto& path : paths) {
    progress.Update(static_cast<double>(walks.size()));
    formats::SensorLog log = LoadLog(path);
    RequireHeadingInput(log, settings);
    if (log.truth.size() < 2) {
      throw CommandError(path + ": needs at least two ground-truth points (waypoints / POSI)");
    }
    walks.push_back({log.source, std::move(log.accel), std::move(log.gyro), std::move(log.mag),
                     std::move(log.wifi), std::move(log.truth), std::move(log.rotation_vector),
                     log.metadata.count("phone") != 0 ? log.metadata.at("phone") : ""});
  }
  return walks;
}

// One PNG per walk: trajectory, truth, and a dashed link from each truth point to its estimate.
std::optional<std::string> PlotWalk(const nav::RecordedWalk& walk, const nav::WalkEvaluation& r,
                                    const std::string& plot_dir) {
  formats::PlotSpec spec;
  spec.title = fs::path(walk.name).filename().string() +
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
  for (const auto& p : walk.truth) {
    truth.x.push_back(p.x_m);
    truth.y.push_back(p.y_m);
  }
  formats::PlotSeries links{"error at truth points", {}, {}, "lines dt 2"};
  // gnuplot breaks lines at blank rows: NaN separates the links.
  for (const auto& e : r.evaluation.errors) {
    links.x.insert(links.x.end(), {e.truth_m.x(), e.estimate_m.x(), std::nan("")});
    links.y.insert(links.y.end(), {e.truth_m.y(), e.estimate_m.y(), std::nan("")});
  }
  spec.series = {est, truth, links};
  const auto png = fs::path(plot_dir) / (fs::path(walk.name).stem().string() + ".png");
  const formats::PlotResult plotted = formats::WritePlot(spec, png);
  if (plotted.written) return png.string();
  std::cerr << "apmap: warning: " << plotted.message << '\n';
  return std::nullopt;
}

void PrintJson(const std::vector<nav::RecordedWalk>& walks,
               const std::vector<nav::WalkEvaluation>& results, const nav::PooledTrackError& all,
               const nav::ErrorModelFit& fit, const std::vector<std::string>& plots,
               const std::optional<double>& best_step_m, const std::vector<double>& rotations_rad) {
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t k = 0; k < results.size(); ++k) {
    const nav::TrackEvaluation& e = results[k].evaluation;
    rows.push_back({{"log", walks[k].name},
                    {"points", e.errors.size()},
                    {"mean_m", e.mean_m},
                    {"median_m", e.median_m},
                    {"p90_m", e.p90_m},
                    {"max_m", e.max_m},
                    {"ate_m", e.ate_m},
                    {"rte_m", e.rte_m}});
    if (k < rotations_rad.size()) rows.back()["map_rotation_deg"] = rotations_rad[k] * 180.0 / M_PI;
  }
  nlohmann::json doc = {{"walks", rows},
                        {"all",
                         {{"points", all.points},
                          {"median_m", all.median_m},
                          {"p90_m", all.p90_m},
                          {"max_m", all.max_m},
                          {"ate_m", all.ate_m}}},
                        {"error_model",
                         {{"usable", fit.summary.usable},
                          {"samples", fit.samples},
                          {"c", fit.model.c_m},
                          {"k1", fit.model.k1_mps},
                          {"k2", fit.model.k2},
                          {"residual_std_m", fit.summary.residual_std}}},
                        {"plots", plots}};
  if (best_step_m) doc["best_step_length_m"] = *best_step_m;
  cli::PrintJson(doc);
}

void PrintTable(const std::vector<nav::RecordedWalk>& walks,
                const std::vector<nav::WalkEvaluation>& results, const nav::PooledTrackError& all,
                const nav::ErrorModelFit& fit, const std::optional<double>& best_step_m) {
  std::cout << fmt::format("{:<40} {:>6} {:>8} {:>8} {:>8} {:>8} {:>8}\n", "walk", "points",
                           "median", "p90", "max", "ATE", "RTE");
  for (std::size_t k = 0; k < results.size(); ++k) {
    const nav::TrackEvaluation& e = results[k].evaluation;
    std::cout << fmt::format("{:<40} {:>6} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f}\n",
                             fs::path(walks[k].name).filename().string(), e.errors.size(),
                             e.median_m, e.p90_m, e.max_m, e.ate_m, e.rte_m);
  }
  std::cout << fmt::format("{:<40} {:>6} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f}\n", "all (m)",
                           all.points, all.median_m, all.p90_m, all.max_m, all.ate_m);
  if (best_step_m) std::cout << fmt::format("best single step length: {:.3f} m\n", *best_step_m);
  const nav::ErrorModel thesis_model;
  std::cout << fmt::format("error model e(t, d) = c + k1·t + k2·d over {} points{}:\n", fit.samples,
                           fit.summary.usable ? "" : " (not usable: too few or degenerate points)");
  std::cout << fmt::format(
      "  fitted:  c = {:+.4f} m, k1 = {:.4f} m/s, k2 = {:.4f}  (residual {:.2f} m)\n",
      fit.model.c_m, fit.model.k1_mps, fit.model.k2, fit.summary.residual_std);
  std::cout << fmt::format("  thesis:  c = {:+.4f} m, k1 = {:.4f} m/s, k2 = {:.4f}  (eq. 8.4.1)\n",
                           thesis_model.c_m, thesis_model.k1_mps, thesis_model.k2);
}

void RunEvalTrack(const EvalOptions& o) {
  nav::NavigatorSettings settings = o.nav.Settings();
  if (o.nav.absolute_start && !o.absolute_heading && !o.nav.map_rotation_deg) {
    throw CommandError("--absolute-start needs --absolute-heading or --map-rotation-deg", 2);
  }
  if (o.absolute_heading &&
      settings.tracker.orientation.heading_source == nav::HeadingSource::kGyro) {
    throw CommandError("--absolute-heading needs --heading-source ahrs or rotation-vector", 2);
  }
  RequireInputFiles(o.logs);
  CommandFiles files{.inputs = o.logs};
  for (const std::string& log : o.logs) {  // PlotWalk's names
    if (o.plot_dir.empty()) break;
    files.plots.push_back(
        (fs::path(o.plot_dir) / (fs::path(log).stem().string() + ".png")).string());
  }
  RefuseToOverwriteInputs(files);
  const std::vector<nav::RecordedWalk> walks = ReadWalks(o.logs, settings);
  std::optional<double> best_step_m;
  if (o.fit_step_length) {
    ProgressBar progress("fitting step length", 22.0);  // 2 + 20 golden-section evaluations
    best_step_m = nav::FitConstantStepLength(walks, settings, {}, [&](int done) {
                    progress.Update(done);
                  }).step_length_m;
    settings.tracker.step_length.model = nav::StepLengthSettings::Model::kConstant;
    settings.tracker.step_length.constant_m = *best_step_m;
  }
  std::vector<nav::WalkEvaluation> results;
  std::vector<double> rotations_rad;
  std::vector<double> step_scales;
  if (o.fitted_step_length) {  // per device, leave-one-walk-out
    if (o.fit_step_length || o.absolute_heading) {
      throw CommandError(
          "--fitted-step-length goes with neither --fit-step-length nor "
          "--absolute-heading",
          2);
    }
    step_scales = nav::LeaveOneOutStepScales(walks, settings);
    for (std::size_t i = 0; i < walks.size(); ++i) {
      const double s = std::isfinite(step_scales[i]) ? step_scales[i] : 1.0;
      results.push_back(nav::EvaluateWalk(walks[i], nav::WithStepScale(settings, s)));
    }
  } else if (o.absolute_heading) {
    nav::AbsoluteHeadingEvaluation a = nav::EvaluateWalksAbsoluteHeading(
        walks, settings,
        o.nav.absolute_start ? nav::HeadingReference::kAbsoluteStart
                             : nav::HeadingReference::kAbsolute);
    results = std::move(a.walks);
    rotations_rad = std::move(a.rotation_rad);
  } else {
    results = nav::EvaluateWalks(walks, settings);
  }
  const nav::PooledTrackError all = nav::PoolTrackErrors(results);
  const nav::ErrorModelFit fit = nav::FitErrorModelOverWalks(results);
  std::vector<std::string> plots;
  if (!o.plot_dir.empty()) {
    fs::create_directories(o.plot_dir);
    for (std::size_t k = 0; k < results.size(); ++k) {
      if (auto png = PlotWalk(walks[k], results[k], o.plot_dir)) plots.push_back(*png);
    }
  }
  if (o.json) {
    PrintJson(walks, results, all, fit, plots, best_step_m, rotations_rad);
    return;
  }
  PrintTable(walks, results, all, fit, best_step_m);
  if (!step_scales.empty()) {
    std::cout << "fitted step scale (per device, leave-one-walk-out; m or K):";
    for (const double v : step_scales) std::cout << fmt::format(" {:.3f}", v);
    std::cout << '\n';
  }
  if (!rotations_rad.empty()) {
    std::cout << "map rotation (leave-one-walk-out), deg:";
    for (const double r : rotations_rad) std::cout << fmt::format(" {:.1f}", r * 180.0 / M_PI);
    std::cout << '\n';
  }
  for (const auto& p : plots) std::cout << "wrote " << p << '\n';
}

}  // namespace

void RegisterEvalTrackCommand(CLI::App& app) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand(
      "eval-track",
      "Compare dead reckoning with the logs' ground truth; fit the error model e(t, d)");
  cmd->add_option("LOG", o->logs, "Phone logs with ground truth (waypoints / POSI)")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_option("--plot", o->plot_dir,
                  "Write one PNG per walk (trajectory vs ground truth) here");
  cmd->add_flag("--fit-step-length", o->fit_step_length,
                "Also find the single constant step length that minimises the median error");
  cmd->add_flag("--fitted-step-length", o->fitted_step_length,
                "Step length fitted per device: each walk with the scale of the step-length "
                "model (constant L or Weinberg K) fitted to the other walks' truth path length");
  cmd->add_flag("--absolute-heading", o->absolute_heading,
                "With --heading-source ahrs|rotation-vector: absolute heading, each walk with the "
                "map rotation estimated from the other walks (leave-one-walk-out)");
  cmd->add_flag("--json", o->json, "Print one JSON document");
  o->nav.Add(*cmd);
  o->nav.absolute_allowed_without_rotation = true;
  cmd->callback([o] { RunEvalTrack(*o); });
}

}  // namespace apmap::cli
