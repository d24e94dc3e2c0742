// apmap eval-position: position people with the AP map (issue 10). `--wifi-only` positions
// every WiFi scan of each log alone (position::LocateScan) and scores it against the log's
// ground truth interpolated in time (position/scan_evaluation.h); docs/position.md.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apmap/formats/ap_map_file.h"
#include "apmap/formats/log_reader.h"
#include "apmap/formats/plot.h"
#include "apmap/position/scan_evaluation.h"
#include "cli_common.h"
#include "commands.h"

namespace apmap::cli {
namespace {

constexpr const char* kCdfName = "position_cdf.png";

struct EvalPositionOptions {
  std::vector<std::string> logs;
  std::vector<std::string> aps;  // one map for all logs, or one per log (leave-one-walk-out)
  bool wifi_only = false;
  bool json = false;
  bool no_negative_info = false;
  std::string plot_dir;
};

struct WalkScore {
  std::string file;
  position::WalkScanEvaluation evaluation;
  position::ErrorSummary summary;
};

nlohmann::json SummaryJson(const position::ErrorSummary& s) {
  return {{"points", s.points},
          {"median_m", s.median_m},
          {"p90_m", s.p90_m},
          {"mean_m", s.mean_m},
          {"coverage_95", s.coverage}};
}

void PlotCdf(const std::vector<position::ScoredFix>& fixes, const std::string& dir) {
  std::vector<double> errors;
  for (const auto& f : fixes) errors.push_back(f.error_m);
  std::sort(errors.begin(), errors.end());
  formats::PlotSeries cdf{"single-scan WiFi fixes", errors, {}, "lines lw 2"};
  for (std::size_t k = 0; k < errors.size(); ++k) {
    cdf.y.push_back(static_cast<double>(k + 1) / static_cast<double>(errors.size()));
  }
  formats::PlotSpec spec;
  spec.title = "Position error CDF (eval-position --wifi-only)";
  spec.x_label = "error (m)";
  spec.y_label = "fraction of scans";
  spec.series.push_back(std::move(cdf));
  std::filesystem::create_directories(dir);
  const auto image = std::filesystem::path(dir) / kCdfName;
  const formats::PlotResult result = formats::WritePlot(spec, image);
  if (!result.written) std::cerr << "apmap: warning: no plot: " << result.message << '\n';
}

void RunEvalPosition(const EvalPositionOptions& o) {
  if (!o.wifi_only) {
    throw CommandError("eval-position: only --wifi-only is implemented so far (issue 10)", 2);
  }
  if (o.aps.size() != 1 && o.aps.size() != o.logs.size()) {
    throw CommandError(fmt::format("--aps: give one map or one per log ({} logs, {} maps)",
                                   o.logs.size(), o.aps.size()),
                       2);
  }
  position::ScanSettings settings;
  settings.negative_information = !o.no_negative_info;
  RequireInputFiles(o.logs);
  RequireInputFiles(o.aps);
  std::vector<std::string> inputs = o.logs;
  inputs.insert(inputs.end(), o.aps.begin(), o.aps.end());
  RefuseToOverwriteInputs(
      {.inputs = inputs,
       .plots = {o.plot_dir.empty() ? std::string()
                                    : (std::filesystem::path(o.plot_dir) / kCdfName).string()}});
  std::vector<position::ApMap> maps;
  for (const std::string& path : o.aps) maps.push_back(formats::ReadApMap(path));
  std::vector<WalkScore> walks;
  std::vector<position::ScoredFix> all;
  ProgressBar progress("eval-position", static_cast<double>(o.logs.size()));
  for (std::size_t k = 0; k < o.logs.size(); ++k) {
    progress.Update(static_cast<double>(k));
    const formats::SensorLog log = formats::ReadSensorLog(std::filesystem::path(o.logs[k]));
    if (log.truth.empty()) throw CommandError(o.logs[k] + ": the log has no ground truth");
    WalkScore w;
    w.file = o.logs[k];
    w.evaluation =
        position::EvaluateScans(maps[maps.size() == 1 ? 0 : k], log.wifi, log.truth, settings);
    w.summary = position::Summarise(w.evaluation.fixes);
    all.insert(all.end(), w.evaluation.fixes.begin(), w.evaluation.fixes.end());
    walks.push_back(std::move(w));
  }
  progress.Finish();
  const position::ErrorSummary pooled = position::Summarise(all);
  if (!o.plot_dir.empty()) PlotCdf(all, o.plot_dir);
  if (o.json) {
    nlohmann::json walks_json = nlohmann::json::array();
    for (const WalkScore& w : walks) {
      nlohmann::json errors = nlohmann::json::array();
      for (const auto& f : w.evaluation.fixes) errors.push_back(f.error_m);
      nlohmann::json j = SummaryJson(w.summary);
      j.erase("mean_m");
      j["file"] = w.file;
      j["errors_m"] = errors;
      j["no_fix"] = w.evaluation.no_fix;
      j["outside_truth"] = w.evaluation.outside_truth;
      walks_json.push_back(j);
    }
    PrintJson({{"mode", "wifi-only"}, {"all", SummaryJson(pooled)}, {"walks", walks_json}});
    return;
  }
  for (const WalkScore& w : walks) {
    std::cout << fmt::format(
        "{}: {} scans scored, median {:.2f} m, p90 {:.2f} m, {:.0f} % inside r95 ({} without a "
        "map AP, {} outside the truth's time span)\n",
        w.file, w.summary.points, w.summary.median_m, w.summary.p90_m, 100.0 * w.summary.coverage,
        w.evaluation.no_fix, w.evaluation.outside_truth);
  }
  std::cout << fmt::format(
      "all: {} scans, median {:.2f} m, p90 {:.2f} m, mean {:.2f} m, {:.1f} % inside r95\n",
      pooled.points, pooled.median_m, pooled.p90_m, pooled.mean_m, 100.0 * pooled.coverage);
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
  cmd->add_flag("--no-negative-info", o->no_negative_info,
                "do not use the map's unheard APs (negative information)");
  cmd->add_flag("--json", o->json, "print one JSON document");
  cmd->add_option("--plot", o->plot_dir, "write DIR/position_cdf.png (needs gnuplot)");
  cmd->callback([o]() { RunEvalPosition(*o); });
}

}  // namespace apmap::cli
