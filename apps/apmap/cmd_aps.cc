// The AP commands around `locate` (issue 4): eval-aps, convert and `simulate survey`
// (fit-pathloss: cmd_fit_pathloss.cc). Thin: parse, call apmap::locate / apmap::formats, print.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ap_common.h"
#include "apmap/formats/aps/ap_files.h"
#include "apmap/formats/aps/ap_result_files.h"
#include "apmap/formats/datasets/ble_datasets.h"
#include "apmap/formats/plots/plot.h"
#include "apmap/formats/track/measurement_file.h"
#include "apmap/locate/ap_evaluation.h"
#include "apmap/locate/ap_locator.h"
#include "apmap/locate/survey_simulator.h"
#include "cli_common.h"
#include "commands.h"

namespace apmap::cli {
namespace {

using nlohmann::json;

json EvaluationJson(const locate::ApEvaluation& ev) {
  json rows = json::array();
  for (const auto& r : ev.rows) {
    rows.push_back({{"bssid", r.bssid},
                    {"true_x_m", r.true_x_m},
                    {"true_y_m", r.true_y_m},
                    {"est_x_m", NumberOrNull(r.est_x_m)},
                    {"est_y_m", NumberOrNull(r.est_y_m)},
                    {"error_m", NumberOrNull(r.error_m)},
                    {"a_m2", NumberOrNull(r.a_m2)},
                    {"r95_m", NumberOrNull(r.r95_m)},
                    {"inside95", r.inside95 ? json(*r.inside95) : json(nullptr)}});
  }
  return {{"aps", rows},
          {"estimated", ev.estimated},
          {"missing", ev.missing},
          {"median_m", NumberOrNull(ev.median_m)},
          {"p90_m", NumberOrNull(ev.p90_m)},
          {"max_m", NumberOrNull(ev.max_m)},
          {"mean_m", NumberOrNull(ev.mean_m)},
          {"inside95_fraction", NumberOrNull(ev.inside95_fraction)}};
}

void PrintEvaluation(const locate::ApEvaluation& ev,
                     const std::map<std::string, std::string>& names) {
  std::cout << fmt::format("{:<18} {:>18} {:>18} {:>9} {:>8} {:>7} {:>6}\n", "AP", "true position",
                           "estimated", "error_m", "A_m2", "r95_m", "in95");
  for (const auto& r : ev.rows) {
    const auto it = names.find(r.bssid);
    std::cout << fmt::format(
        "{:<18} {:>18} {:>18} {:>9} {:>8} {:>7} {:>6}\n", it != names.end() ? it->second : r.bssid,
        fmt::format("({:.1f}, {:.1f})", r.true_x_m, r.true_y_m),
        r.estimated ? fmt::format("({:.1f}, {:.1f})", r.est_x_m, r.est_y_m) : std::string("-"),
        Fixed(r.error_m), Fixed(r.a_m2, 1), Fixed(r.r95_m),
        r.inside95 ? (*r.inside95 ? "yes" : "no") : "-");
  }
  std::cout << fmt::format(
      "{} estimated, {} missing; error median {} m, p90 {} m, max {} m; inside 95% region: {}\n",
      ev.estimated, ev.missing, Fixed(ev.median_m, 2), Fixed(ev.p90_m, 2), Fixed(ev.max_m, 2),
      std::isfinite(ev.inside95_fraction)
          ? fmt::format("{:.0f}% of {}", 100.0 * ev.inside95_fraction, ev.with_r95)
          : std::string("-"));
}

void WriteCdf(const locate::ApEvaluation& ev, const std::string& path) {
  formats::PlotSpec spec;
  spec.title = "AP position error CDF";
  spec.x_label = "error (m)";
  spec.y_label = "fraction of APs";
  formats::PlotSeries s;
  s.title = "estimates";
  s.style = "steps";
  const auto n = static_cast<double>(ev.sorted_errors_m.size());
  for (std::size_t k = 0; k < ev.sorted_errors_m.size(); ++k) {
    s.x.push_back(ev.sorted_errors_m[k]);
    s.y.push_back(static_cast<double>(k + 1) / n);
  }
  spec.series.push_back(std::move(s));
  const formats::PlotResult res = formats::WritePlot(spec, path);
  if (!res.written) std::cerr << "apmap: warning: " << res.message << '\n';
}

// --- simulate survey -------------------------------------------------------------------------

void RunSurvey(unsigned seed, const std::string& output, const std::string& truth_path,
               bool as_json) {
  locate::SurveySettings ss;
  ss.seed = seed;
  const locate::Survey survey = locate::SimulateSurvey(ss);
  if (!output.empty())
    formats::WriteMeasurements(std::filesystem::path(output), survey.measurements);
  std::vector<formats::ApTruth> truth;
  std::map<std::string, std::string> names;
  std::vector<locate::KnownAp> known;
  for (const auto& ap : survey.aps) {
    truth.push_back({ap.bssid, ap.x_m, ap.y_m, 0, false});
    names[ap.bssid] = ap.name;
    known.push_back({ap.bssid, ap.x_m, ap.y_m});
  }
  if (!truth_path.empty()) formats::WriteApTruth(std::filesystem::path(truth_path), truth);
  json doc = {{"walks", survey.walks}, {"measurements", survey.measurements.size()}};
  if (!as_json) {
    std::cout << fmt::format("simulated {} walks, {} measurements of {} APs (seed {})\n",
                             survey.walks, survey.measurements.size(), survey.aps.size(), seed);
  }
  for (locate::Method m : {locate::Method::kThesis, locate::kDefaultMethod}) {
    locate::LocateSettings s;
    s.method = m;
    const locate::LocateSummary sum = locate::LocateAccessPoints(survey.measurements, s);
    const locate::ApEvaluation ev = locate::EvaluateAps(formats::ToEstimatedAps(sum.aps), known);
    if (as_json) {
      doc[std::string(locate::MethodName(m))] = EvaluationJson(ev);
    } else {
      std::cout << "\nTable 10.1 reproduction, --method " << locate::MethodName(m)
                << (m == locate::Method::kThesis ? " (C = -30 dBm, n = 3.75, sigma = 5 + d/3 + e)"
                                                 : " (default)")
                << ":\n";
      PrintEvaluation(ev, names);
    }
  }
  if (as_json) PrintJson(doc);
  if (!as_json && !output.empty()) std::cout << "\nwrote " << output << '\n';
}

}  // namespace

void RegisterApCommands(CLI::App& app, CLI::App& simulate) {
  // eval-aps
  {
    auto est = std::make_shared<std::string>();
    auto truth = std::make_shared<std::string>();
    auto plot = std::make_shared<std::string>();
    auto as_json = std::make_shared<bool>(false);
    CLI::App* cmd = app.add_subcommand(
        "eval-aps", "Compare AP estimates (aps.csv) with the truth (thesis Table 10.1)");
    cmd->add_option("estimates", *est, "aps.csv from apmap locate")
        ->required()
        ->check(CLI::ExistingPath);
    cmd->add_option("truth", *truth, "truth file bssid,x_m,y_m,floor")
        ->required()
        ->check(CLI::ExistingPath);
    cmd->add_option("--plot", *plot, "CDF plot of the errors (PNG; needs gnuplot)");
    cmd->add_flag("--json", *as_json, "print one JSON document");
    cmd->callback([=]() {
      RequireInputFiles({*est, *truth});
      RefuseToOverwriteInputs({.inputs = {*est, *truth}, .plots = {*plot}});
      const auto records = formats::ReadApEstimates(std::filesystem::path(*est));
      const auto known = formats::ReadApTruth(std::filesystem::path(*truth));
      if (known.empty()) throw CommandError(*truth + ": no APs listed");
      const locate::ApEvaluation ev =
          locate::EvaluateAps(formats::ToEstimatedAps(records), formats::ToKnownAps(known));
      std::map<std::string, std::string> names;
      if (!plot->empty() && !ev.sorted_errors_m.empty()) WriteCdf(ev, *plot);
      if (*as_json) {
        PrintJson(EvaluationJson(ev));
      } else {
        PrintEvaluation(ev, names);
      }
    });
  }
  // convert
  {
    auto kind = std::make_shared<std::string>();
    auto dir = std::make_shared<std::string>();
    auto zone = std::make_shared<std::string>("lib");
    auto output = std::make_shared<std::string>();
    auto truth = std::make_shared<std::string>();
    auto as_json = std::make_shared<bool>(false);
    CLI::App* cmd = app.add_subcommand(
        "convert",
        "Convert a BLE data set with known beacon positions (uji-ble, kolakowski-ble) "
        "to a measurement file and a truth file");
    cmd->add_option("format", *kind, "uji-ble | kolakowski-ble")
        ->required()
        ->check(CLI::IsMember({"uji-ble", "kolakowski-ble"}));
    cmd->add_option("dir", *dir, "data set folder")->required()->check(CLI::ExistingDirectory);
    cmd->add_option("--zone", *zone, "uji-ble zone: lib | geo (default lib)")
        ->check(CLI::IsMember({"lib", "geo"}));
    cmd->add_option("-o,--output", *output, "measurement file to write")->required();
    cmd->add_option("--truth", *truth, "truth file to write");
    cmd->add_flag("--json", *as_json, "print one JSON document");
    cmd->callback([=]() {
      RefuseToOverwriteInputs({.input_folders = {*dir}, .outputs = {*output, *truth}});
      const formats::ConvertedDataSet data =
          *kind == "uji-ble" ? formats::ReadUjiBle(*dir, *zone) : formats::ReadKolakowskiBle(*dir);
      formats::WriteMeasurements(std::filesystem::path(*output), data.measurements);
      if (!truth->empty()) formats::WriteApTruth(std::filesystem::path(*truth), data.truth);
      if (*as_json) {
        PrintJson(
            {{"measurements", data.measurements.size()}, {"transmitters", data.truth.size()}});
      } else {
        std::cout << fmt::format("wrote {} measurements of {} transmitters to {}\n",
                                 data.measurements.size(), data.truth.size(), *output);
      }
    });
  }
  // simulate survey
  {
    auto seed = std::make_shared<unsigned>(2011);
    auto output = std::make_shared<std::string>();
    auto truth = std::make_shared<std::string>();
    auto as_json = std::make_shared<bool>(false);
    CLI::App* cmd = simulate.add_subcommand(
        "survey",
        "Simulate the thesis' office test (section 10.2): 18 walks, 6 APs; write the "
        "measurement and truth files and print the Table 10.1-style comparison");
    cmd->add_option("--seed", *seed, "random seed (default 2011)");
    cmd->add_option("-o,--output", *output, "measurement file to write");
    cmd->add_option("--truth", *truth, "truth file to write");
    cmd->add_flag("--json", *as_json, "print one JSON document");
    cmd->callback([=]() { RunSurvey(*seed, *output, *truth, *as_json); });
  }
}

}  // namespace apmap::cli
