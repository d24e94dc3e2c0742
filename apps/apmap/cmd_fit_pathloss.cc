// apmap fit-pathloss (issue 4): the path-loss model R = C - 10 n log10 d fitted per AP and
// pooled from measurements at known AP positions (thesis Table 9.1). Thin: parse, call
// apmap::locate / apmap::radio / apmap::formats, print.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "ap_common.h"
#include "apmap/formats/aps/ap_files.h"
#include "apmap/formats/aps/ap_result_files.h"
#include "apmap/formats/plots/plot.h"
#include "apmap/locate/path_loss_pairs.h"
#include "apmap/radio/path_loss.h"
#include "cli_common.h"
#include "commands.h"

namespace apmap::cli {
namespace {

using nlohmann::json;

// RSSI against log10 d with the pooled fit's line (thesis Fig. 9.2 style).
void WritePathLossPlot(const locate::DistanceRssiPairs& pooled_pairs,
                       const radio::PathLossFit& pooled, const std::string& plot) {
  const std::vector<double>& all_d = pooled_pairs.distance_m;
  const std::vector<double>& all_r = pooled_pairs.rssi_dbm;
  formats::PlotSpec spec;
  spec.title = "RSSI against log10 distance";
  spec.x_label = "log10 d (d in m)";
  spec.y_label = "RSSI (dBm)";
  formats::PlotSeries points{"measurements", {}, {}, "points pt 7 ps 0.3"};
  for (std::size_t k = 0; k < all_d.size(); ++k) {
    points.x.push_back(std::log10(all_d[k]));
    points.y.push_back(all_r[k]);
  }
  spec.series.push_back(std::move(points));
  if (pooled.usable) {
    const auto [lo, hi] = std::minmax_element(all_d.begin(), all_d.end());
    formats::PlotSeries line{
        fmt::format("fit C = {:.1f} dBm, n = {:.2f}", pooled.model.c_dbm, pooled.model.n),
        {std::log10(*lo), std::log10(*hi)},
        {pooled.model.RssiAtDistance(*lo), pooled.model.RssiAtDistance(*hi)},
        "lines lw 2"};
    spec.series.push_back(std::move(line));
  }
  const formats::PlotResult res = formats::WritePlot(spec, plot);
  if (!res.written) std::cerr << "apmap: warning: " << res.message << '\n';
}

void RunFitPathLoss(const std::vector<std::string>& inputs, const std::string& truth_path,
                    const std::string& plot, bool as_json) {
  std::vector<std::string> files = inputs;
  files.push_back(truth_path);
  RefuseToOverwriteInputs({.inputs = files, .plots = {plot}});
  std::size_t skipped = 0;
  const std::vector<Measurement> meas = ReadMeasurementFiles(inputs, skipped);
  RequireInputFile(truth_path);
  const locate::KnownApPairs pairs = locate::PairWithKnownAps(
      meas, formats::ToKnownAps(formats::ReadApTruth(std::filesystem::path(truth_path))));
  const std::vector<double>& all_d = pairs.pooled.distance_m;
  const std::vector<double>& all_r = pairs.pooled.rssi_dbm;
  if (all_d.empty()) throw CommandError("no measurement of a BSSID listed in " + truth_path);
  json rows = json::array();
  if (!as_json) {
    std::cout << fmt::format("{:<18} {:>8} {:>8} {:>8} {:>7}\n", "AP", "C_fit", "n_fit", "std_dB",
                             "pairs");
  }
  const auto emit = [&](const std::string& name, const radio::PathLossFit& f) {
    if (as_json) {
      rows.push_back({{"ap", name},
                      {"usable", f.usable},
                      {"c_dbm", f.usable ? json(f.model.c_dbm) : json(nullptr)},
                      {"n", f.usable ? json(f.model.n) : json(nullptr)},
                      {"residual_std_db", f.usable ? json(f.residual_std_db) : json(nullptr)},
                      {"pairs", f.count}});
    } else {
      std::cout << fmt::format("{:<18} {:>8} {:>8} {:>8} {:>7}\n", name,
                               f.usable ? Fixed(f.model.c_dbm) : "-",
                               f.usable ? Fixed(f.model.n, 2) : "-",
                               f.usable ? Fixed(f.residual_std_db, 2) : "-", f.count);
    }
  };
  for (const auto& [bssid, p] : pairs.per_ap) {
    emit(bssid, radio::FitPathLoss(p.distance_m, p.rssi_dbm));
  }
  const radio::PathLossFit pooled = radio::FitPathLoss(all_d, all_r);
  emit("pooled", pooled);
  if (!plot.empty()) WritePathLossPlot(pairs.pooled, pooled, plot);
  if (as_json) PrintJson({{"fits", rows}});
}

}  // namespace

void RegisterFitPathLossCommand(CLI::App& app) {
  {
    auto inputs = std::make_shared<std::vector<std::string>>();
    auto truth = std::make_shared<std::string>();
    auto plot = std::make_shared<std::string>();
    auto as_json = std::make_shared<bool>(false);
    CLI::App* cmd =
        app.add_subcommand("fit-pathloss",
                           "Fit R = C - 10 n log10 d per AP and pooled from measurements at known "
                           "AP positions (thesis Table 9.1)");
    cmd->add_option("measurements", *inputs, "measurement file(s)")
        ->required()
        ->check(CLI::ExistingPath);
    cmd->add_option("--truth,-t", *truth, "truth file bssid,x_m,y_m,floor")
        ->required()
        ->check(CLI::ExistingPath);
    cmd->add_option("--plot", *plot, "PNG of RSSI against log10 d with the pooled fit");
    cmd->add_flag("--json", *as_json, "print one JSON document");
    cmd->callback([=]() { RunFitPathLoss(*inputs, *truth, *plot, *as_json); });
  }
}

}  // namespace apmap::cli
