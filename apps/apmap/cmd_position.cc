// apmap eval-position: position people with the AP map (issue 10). `--wifi-only` positions
// every WiFi scan of each log alone (position::LocateScan) and scores it against the log's
// ground truth interpolated in time (position/scan_evaluation.h); without it, each log runs
// through the PDR + WiFi particle filter (fusion/recorded_walk_fusion.h) and every ground-truth
// point but the first is scored (position/fused_walk.h); docs/position.md.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apmap/formats/aps/ap_map_file.h"
#include "apmap/formats/logs/log_reader.h"
#include "apmap/formats/plots/plot.h"
#include "apmap/formats/site/floor_plan_file.h"
#include "apmap/fusion/recorded_walk_fusion.h"
#include "apmap/position/scan_evaluation.h"
#include "cli_common.h"
#include "cli_limits.h"
#include "commands.h"
#include "nav_options.h"

namespace apmap::cli {
namespace {

constexpr const char* kCdfName = "position_cdf.png";

struct EvalPositionOptions {
  std::vector<std::string> logs;
  std::vector<std::string> aps;  // one map for all logs, or one per log (leave-one-walk-out)
  bool wifi_only = false;
  bool known_start = false;
  std::string floor_map;
  std::size_t particles = position::ParticleFilterSettings{}.particles;
  std::uint64_t seed = 1;
  double scan_exponent = position::ParticleFilterSettings{}.scan_exponent;
  NavOptions nav;
  bool json = false;
  bool no_negative_info = false;
  double shadowing_correlation = position::LikelihoodSettings{}.shadowing_correlation;
  std::string plot_dir;
};

struct WalkScore {
  std::string file;
  std::vector<position::ScoredFix> fixes;
  std::size_t no_fix = 0, outside_truth = 0;  // --wifi-only; fused: truth before the first point
  position::ErrorSummary summary;
};

// One log through the particle filter, scored at its truth points (all but the first).
WalkScore FuseAndScore(const EvalPositionOptions& o, const std::string& path,
                       const position::ApMap& map, const position::WallMap* walls) {
  const formats::SensorLog log = LoadLog(path);
  if (log.truth.size() < 2) throw CommandError(path + ": the log has fewer than two truth points");
  const nav::NavigatorSettings nav_settings = o.nav.Settings();
  RequireHeadingInput(log, nav_settings);
  std::optional<fusion::FusionStart> start;
  if (o.known_start) {
    start = fusion::StartFromTruth(log.truth);
    if (!start) throw CommandError(path + ": no two distinct truth points for a known start");
  }
  position::ParticleFilterSettings settings;
  settings.particles = o.particles;
  settings.seed = o.seed;
  settings.scan_exponent = o.scan_exponent;
  settings.scan.negative_information = !o.no_negative_info;
  settings.scan.likelihood.shadowing_correlation = o.shadowing_correlation;
  const auto trajectory =
      fusion::FuseRecordedWalk(Streams(log), map, walls, start, nav_settings, settings);
  const position::WalkFusionEvaluation e = position::EvaluateFusedWalk(trajectory, log.truth);
  return {path, e.points, 0, e.before_first_point, position::Summarise(e.points)};
}

nlohmann::json SummaryJson(const position::ErrorSummary& s) {
  return {{"points", s.points},
          {"median_m", s.median_m},
          {"p90_m", s.p90_m},
          {"mean_m", s.mean_m},
          {"coverage_95", s.coverage}};
}

void PlotCdf(const std::vector<position::ScoredFix>& fixes, const std::string& dir,
             const std::string& what) {
  std::vector<double> errors;
  for (const auto& f : fixes) errors.push_back(f.error_m);
  std::sort(errors.begin(), errors.end());
  formats::PlotSeries cdf{what, errors, {}, "lines lw 2"};
  for (std::size_t k = 0; k < errors.size(); ++k) {
    cdf.y.push_back(static_cast<double>(k + 1) / static_cast<double>(errors.size()));
  }
  formats::PlotSpec spec;
  spec.title = "Position error CDF (eval-position)";
  spec.x_label = "error (m)";
  spec.y_label = "fraction of scans";
  spec.series.push_back(std::move(cdf));
  std::filesystem::create_directories(dir);
  const auto image = std::filesystem::path(dir) / kCdfName;
  const formats::PlotResult result = formats::WritePlot(spec, image);
  if (!result.written) std::cerr << "apmap: warning: no plot: " << result.message << '\n';
}

void RunEvalPosition(const EvalPositionOptions& o) {
  if (o.wifi_only && (o.known_start || !o.floor_map.empty())) {
    throw CommandError("--known-start and --floor-map are for the particle filter, not --wifi-only",
                       2);
  }
  if (o.aps.size() != 1 && o.aps.size() != o.logs.size()) {
    throw CommandError(fmt::format("--aps: give one map or one per log ({} logs, {} maps)",
                                   o.logs.size(), o.aps.size()),
                       2);
  }
  position::ScanSettings settings;
  settings.negative_information = !o.no_negative_info;
  settings.likelihood.shadowing_correlation = o.shadowing_correlation;
  RequireInputFiles(o.logs);
  RequireInputFiles(o.aps);
  if (!o.floor_map.empty()) RequireInputFile(o.floor_map);
  std::vector<std::string> inputs = o.logs;
  inputs.insert(inputs.end(), o.aps.begin(), o.aps.end());
  inputs.push_back(o.floor_map);
  RefuseToOverwriteInputs(
      {.inputs = inputs,
       .plots = {o.plot_dir.empty() ? std::string()
                                    : (std::filesystem::path(o.plot_dir) / kCdfName).string()}});
  std::vector<position::ApMap> maps;
  for (const std::string& path : o.aps) maps.push_back(formats::ReadApMap(path));
  std::optional<position::WallMap> walls;
  if (!o.floor_map.empty()) walls.emplace(formats::ReadFloorPlanWalls(o.floor_map));
  std::vector<WalkScore> walks;
  std::vector<position::ScoredFix> all;
  ProgressBar progress("eval-position", static_cast<double>(o.logs.size()));
  for (std::size_t k = 0; k < o.logs.size(); ++k) {
    progress.Update(static_cast<double>(k));
    const position::ApMap& map = maps[maps.size() == 1 ? 0 : k];
    WalkScore w;
    if (o.wifi_only) {
      const formats::SensorLog log = formats::ReadSensorLog(std::filesystem::path(o.logs[k]));
      if (log.truth.empty()) throw CommandError(o.logs[k] + ": the log has no ground truth");
      const position::WalkScanEvaluation e =
          position::EvaluateScans(map, log.wifi, log.truth, settings);
      w = {o.logs[k], e.fixes, e.no_fix, e.outside_truth, position::Summarise(e.fixes)};
    } else {
      w = FuseAndScore(o, o.logs[k], map, walls ? &*walls : nullptr);
    }
    all.insert(all.end(), w.fixes.begin(), w.fixes.end());
    walks.push_back(std::move(w));
  }
  progress.Finish();
  const position::ErrorSummary pooled = position::Summarise(all);
  const std::string mode =
      o.wifi_only ? "wifi-only" : (o.known_start ? "filter-known-start" : "filter-unknown-start");
  if (!o.plot_dir.empty()) {
    PlotCdf(all, o.plot_dir, o.wifi_only ? "single-scan WiFi fixes" : "PDR + WiFi particle filter");
  }
  if (o.json) {
    nlohmann::json walks_json = nlohmann::json::array();
    for (const WalkScore& w : walks) {
      nlohmann::json errors = nlohmann::json::array(), radii = nlohmann::json::array();
      for (const auto& f : w.fixes) errors.push_back(f.error_m), radii.push_back(f.fix.r95_m);
      nlohmann::json j = SummaryJson(w.summary);
      j.erase("mean_m");
      j["file"] = w.file;
      j["errors_m"] = errors;
      j["r95_m"] = radii;
      if (o.wifi_only) {
        j["no_fix"] = w.no_fix;
        j["outside_truth"] = w.outside_truth;
      } else {
        j["before_first_point"] = w.outside_truth;
      }
      walks_json.push_back(j);
    }
    PrintJson({{"mode", mode}, {"all", SummaryJson(pooled)}, {"walks", walks_json}});
    return;
  }
  const char* unit = o.wifi_only ? "scans" : "truth points";
  for (const WalkScore& w : walks) {
    std::cout << fmt::format("{}: {} {} scored, median {:.2f} m, p90 {:.2f} m, {:.0f} % inside r95",
                             w.file, w.summary.points, unit, w.summary.median_m, w.summary.p90_m,
                             100.0 * w.summary.coverage);
    std::cout << (o.wifi_only
                      ? fmt::format(" ({} without a map AP, {} outside the truth's time "
                                    "span)\n",
                                    w.no_fix, w.outside_truth)
                      : fmt::format(" ({} before the first fused point)\n", w.outside_truth));
  }
  std::cout << fmt::format(
      "{}: {} {}, median {:.2f} m, p90 {:.2f} m, mean {:.2f} m, {:.1f} % inside r95\n",
      o.wifi_only ? std::string("all") : "all (" + mode + ")", pooled.points, unit, pooled.median_m,
      pooled.p90_m, pooled.mean_m, 100.0 * pooled.coverage);
}

}  // namespace

void RegisterPositionCommands(CLI::App& app) {
  auto o = std::make_shared<EvalPositionOptions>();
  CLI::App* cmd = app.add_subcommand(
      "eval-position",
      "Position every WiFi scan of each log with an AP map and score it against the log's "
      "ground truth (docs/position.md)");
  cmd->add_option("LOG", o->logs, "Phone logs with ground truth")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_option("--aps", o->aps,
                  "AP map (aps.csv of apmap locate); one for all logs, or one per log in order")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_flag("--wifi-only", o->wifi_only, "position every scan alone (single-scan fixes)");
  cmd->add_flag("--known-start", o->known_start,
                "particle filter: start at the first truth point, heading to the second "
                "(default: unknown start)");
  cmd->add_option("--floor-map", o->floor_map,
                  "particle filter: floor plan GeoJSON whose walls the walker does not cross")
      ->check(CLI::ExistingPath);
  cmd->add_option("--particles", o->particles, "particle filter: number of particles")
      ->check(InRange(1, 1e6));
  cmd->add_option("--seed", o->seed, "particle filter: random seed");
  cmd->add_option("--scan-exponent", o->scan_exponent,
                  "particle filter: each scan's likelihood to this power, (0, 1]")
      ->check(InRange(1e-3, 1.0));
  o->nav.Add(*cmd);
  cmd->add_flag("--no-negative-info", o->no_negative_info,
                "do not use the map's unheard APs (negative information)");
  cmd->add_option("--shadowing-correlation", o->shadowing_correlation,
                  "fraction of the shadowing common to all readings of a scan (marginalised; 0: "
                  "readings independent)")
      ->check(InRange(0.0, 0.95));
  cmd->add_flag("--json", o->json, "print one JSON document");
  cmd->add_option("--plot", o->plot_dir, "write DIR/position_cdf.png (needs gnuplot)");
  cmd->callback([o]() { RunEvalPosition(*o); });
  RegisterPositionWalkCommand(app);  // `apmap position` (cmd_position_walk.cc)
}

}  // namespace apmap::cli
