// apmap eval-position: position people with the AP map (issue 10). `--wifi-only` positions
// every WiFi scan of each log alone (position::LocateScan) and scores it against the log's
// ground truth interpolated in time (position/scan_evaluation.h); without it, each log runs
// through the PDR + WiFi particle filter (fusion/recorded_walk_fusion.h) and every ground-truth
// point but the first is scored (position/fused_walk.h); docs/position.md.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apmap/formats/aps/ap_map_file.h"
#include "apmap/formats/logs/log_reader.h"
#include "apmap/formats/plots/plot.h"
#include "apmap/formats/site/floor_plan_file.h"
#include "apmap/fusion/recorded_walk_fusion.h"
#include "apmap/position/fingerprint_knn.h"
#include "apmap/position/scan_evaluation.h"
#include "cli_common.h"
#include "cli_limits.h"
#include "commands.h"
#include "filter_options.h"
#include "nav_options.h"

namespace apmap::cli {
namespace {

constexpr const char* kCdfName = "position_cdf.png";

struct EvalPositionOptions {
  std::vector<std::string> logs;
  std::vector<std::string> aps;  // one map for all logs, or one per log (leave-one-walk-out)
  bool wifi_only = false;
  std::size_t knn = 0;  // > 0: the kNN fingerprinting baseline instead of the map
  bool known_start = false;
  std::string floor_map;
  FilterOptions filter;
  NavOptions nav;
  bool json = false;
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
  const auto trajectory =
      fusion::FuseRecordedWalk(Streams(log), map, walls, start, nav_settings, o.filter.Filter());
  const position::WalkFusionEvaluation e = position::EvaluateFusedWalk(trajectory, log.truth);
  return {path, e.points, 0, e.before_first_point, position::Summarise(e.points)};
}

nlohmann::json SummaryJson(const position::ErrorSummary& s) {
  return {{"points", s.points}, {"median_m", s.median_m},    {"p90_m", s.p90_m},
          {"mean_m", s.mean_m}, {"coverage_95", s.coverage}, {"median_r95_m", s.median_r95_m}};
}

// "91.0 % inside r95 (median r95 31.3 m)"; a method without a 95 % radius (kNN) says so.
std::string CoverageText(const position::ErrorSummary& s, int decimals) {
  if (std::isnan(s.coverage)) return "no r95";
  return fmt::format("{:.{}f} % inside r95 (median r95 {:.1f} m)", 100.0 * s.coverage, decimals,
                     s.median_r95_m);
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

// The logs' scans and truth, read once (the kNN baseline's database is the other logs).
struct ScansAndTruth {
  std::vector<position::Scan> scans;
  std::vector<TruthPoint> truth;
};

ScansAndTruth ReadScansAndTruth(const std::string& path) {
  formats::SensorLog log = formats::ReadSensorLog(std::filesystem::path(path));
  if (log.truth.empty()) throw CommandError(path + ": the log has no ground truth");
  return {std::move(log.wifi), std::move(log.truth)};
}

// Leave-one-walk-out kNN: one database of every log's scans, each at its truth interpolated in
// time (the survey a fingerprinting system needs; scans outside a log's truth span are not in
// it) and tagged with its log's index; log k's scans are located against the others' (tag k
// left out).
position::FingerprintKnn KnnDatabase(const std::vector<ScansAndTruth>& logs,
                                     std::size_t neighbours) {
  position::FingerprintKnn knn({.k = neighbours});
  for (std::size_t j = 0; j < logs.size(); ++j) {
    for (const position::Scan& scan : logs[j].scans) {
      const auto at = position::InterpolateTruth(logs[j].truth, scan.t_s);
      if (at) knn.Add(scan, at->x_m, at->y_m, j);
    }
  }
  return knn;
}

position::WalkScanEvaluation EvaluateKnn(const position::FingerprintKnn& knn,
                                         const std::vector<ScansAndTruth>& logs, std::size_t k) {
  return position::EvaluateScans(
      [&knn, k](const position::Scan& scan) { return knn.Locate(scan, k); }, logs[k].scans,
      logs[k].truth);
}

void CheckEvalPositionOptions(const EvalPositionOptions& o) {
  if (o.wifi_only && (o.known_start || !o.floor_map.empty())) {
    throw CommandError("--known-start and --floor-map are for the particle filter, not --wifi-only",
                       2);
  }
  if (o.knn > 0) {
    if (!o.wifi_only) throw CommandError("--knn is a single-scan baseline: give --wifi-only", 2);
    if (!o.aps.empty()) throw CommandError("--knn uses the other logs, not an AP map (--aps)", 2);
    if (o.logs.size() < 2) throw CommandError("--knn needs at least two logs", 2);
    return;
  }
  if (o.aps.empty()) throw CommandError("--aps is required (or --wifi-only --knn K)", 2);
  if (o.aps.size() != 1 && o.aps.size() != o.logs.size()) {
    throw CommandError(fmt::format("--aps: give one map or one per log ({} logs, {} maps)",
                                   o.logs.size(), o.aps.size()),
                       2);
  }
}

void RunEvalPosition(const EvalPositionOptions& o) {
  CheckEvalPositionOptions(o);
  const position::ScanSettings settings = o.filter.Scan();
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
  std::vector<ScansAndTruth> knn_logs;
  std::optional<position::FingerprintKnn> knn;
  if (o.knn > 0) {
    for (const std::string& path : o.logs) knn_logs.push_back(ReadScansAndTruth(path));
    knn.emplace(KnnDatabase(knn_logs, o.knn));
  }
  std::vector<WalkScore> walks;
  std::vector<position::ScoredFix> all;
  ProgressBar progress("eval-position", static_cast<double>(o.logs.size()));
  for (std::size_t k = 0; k < o.logs.size(); ++k) {
    progress.Update(static_cast<double>(k));
    WalkScore w;
    if (o.knn > 0) {
      const position::WalkScanEvaluation e = EvaluateKnn(*knn, knn_logs, k);
      w = {o.logs[k], e.fixes, e.no_fix, e.outside_truth, position::Summarise(e.fixes)};
    } else if (o.wifi_only) {
      const ScansAndTruth log = ReadScansAndTruth(o.logs[k]);
      const position::WalkScanEvaluation e =
          position::EvaluateScans(maps[maps.size() == 1 ? 0 : k], log.scans, log.truth, settings);
      w = {o.logs[k], e.fixes, e.no_fix, e.outside_truth, position::Summarise(e.fixes)};
    } else {
      w = FuseAndScore(o, o.logs[k], maps[maps.size() == 1 ? 0 : k], walls ? &*walls : nullptr);
    }
    all.insert(all.end(), w.fixes.begin(), w.fixes.end());
    walks.push_back(std::move(w));
  }
  progress.Finish();
  const position::ErrorSummary pooled = position::Summarise(all);
  const std::string mode =
      o.knn > 0 ? "wifi-only-knn"
                : (o.wifi_only ? "wifi-only"
                               : (o.known_start ? "filter-known-start" : "filter-unknown-start"));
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
        nlohmann::json flags = nlohmann::json::array();
        for (const auto& f : w.fixes) flags.push_back(position::FixFlagNames(f.fix.flags));
        j["flags"] = flags;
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
    std::cout << fmt::format("{}: {} {} scored, median {:.2f} m, p90 {:.2f} m, {}", w.file,
                             w.summary.points, unit, w.summary.median_m, w.summary.p90_m,
                             CoverageText(w.summary, 0));
    std::cout << (o.wifi_only
                      ? fmt::format(" ({} without {}, {} outside the truth's time span)\n",
                                    w.no_fix, o.knn > 0 ? "a BSSID of the database" : "a map AP",
                                    w.outside_truth)
                      : fmt::format(" ({} before the first fused point)\n", w.outside_truth));
  }
  std::cout << fmt::format("{}: {} {}, median {:.2f} m, p90 {:.2f} m, mean {:.2f} m, {}\n",
                           o.wifi_only ? std::string("all") : "all (" + mode + ")", pooled.points,
                           unit, pooled.median_m, pooled.p90_m, pooled.mean_m,
                           CoverageText(pooled, 1));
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
      ->check(CLI::ExistingPath);
  cmd->add_flag("--wifi-only", o->wifi_only, "position every scan alone (single-scan fixes)");
  cmd->add_option("--knn", o->knn,
                  "--wifi-only baseline instead of an AP map: cosine kNN fingerprinting with K "
                  "neighbours over the other logs' scans at their ground truth")
      ->check(InRange(1, 1000));
  cmd->add_flag("--known-start", o->known_start,
                "particle filter: start at the first truth point, heading to the second "
                "(default: unknown start)");
  cmd->add_option("--floor-map", o->floor_map,
                  "particle filter: floor plan GeoJSON whose walls the walker does not cross")
      ->check(CLI::ExistingPath);
  o->filter.Add(*cmd);
  o->nav.Add(*cmd);
  cmd->add_flag("--json", o->json, "print one JSON document");
  cmd->add_option("--plot", o->plot_dir, "write DIR/position_cdf.png (needs gnuplot)");
  cmd->callback([o]() { RunEvalPosition(*o); });
  RegisterPositionWalkCommand(app);  // `apmap position` (cmd_position_walk.cc)
}

}  // namespace apmap::cli
