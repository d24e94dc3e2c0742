// `apmap eval` (issue 8): every method on every available data set with known transmitter
// positions, one report. Thin: find and read the sets (apmap::formats), compare the methods
// (locate/method_comparison.h), write the report (formats/aps/eval_report.h), print.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apmap/formats/aps/ap_files.h"
#include "apmap/formats/aps/eval_report.h"
#include "apmap/formats/datasets/ble_datasets.h"
#include "apmap/formats/track/measurement_file.h"
#include "apmap/locate/ap_locator.h"
#include "apmap/locate/method_comparison.h"
#include "apmap/locate/survey_simulator.h"
#include "cli_common.h"
#include "cli_limits.h"
#include "commands.h"

namespace apmap::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct EvalOptions {
  std::string data = "../shared/data";
  std::vector<std::string> sets;     // NAME=MEAS,TRUTH
  std::vector<std::string> methods;  // names; empty: all
  bool no_sim = false;
  int threads = 0;
  std::string output = "eval-out";
  bool json = false;
};

struct SetFiles {
  std::string name, measurements, truth;
};

json NumberOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::vector<locate::KnownAp> Known(const std::vector<formats::ApTruth>& truth) {
  std::vector<locate::KnownAp> out;
  for (const formats::ApTruth& t : truth) out.push_back({t.bssid, t.x_m, t.y_m});
  return out;
}

std::vector<locate::Method> ParseMethods(const std::vector<std::string>& names) {
  std::vector<locate::Method> out;
  if (names.empty()) {
    const auto all = locate::AllMethods();
    return locate::WithBaselines(std::vector<locate::Method>(all.begin(), all.end()));
  }
  for (const std::string& name : names) {
    const std::optional<locate::Method> m = locate::MethodFromName(name);
    if (!m) {
      std::string known;
      for (locate::Method k : locate::AllMethods())
        known += fmt::format("{}{}", known.empty() ? "" : ", ", locate::MethodName(k));
      throw CommandError(fmt::format("--methods: unknown method '{}' (known: {})", name, known), 2);
    }
    out.push_back(*m);
  }
  return locate::WithBaselines(out);
}

SetFiles ParseSet(const std::string& text) {
  const std::size_t eq = text.find('=');
  const std::size_t comma = eq == std::string::npos ? std::string::npos : text.find(',', eq + 1);
  if (eq == 0 || eq == std::string::npos || comma == std::string::npos || comma == eq + 1 ||
      comma + 1 == text.size()) {
    throw CommandError(fmt::format("--set '{}': expected NAME=MEASUREMENTS.csv,TRUTH.csv", text),
                       2);
  }
  return {text.substr(0, eq), text.substr(eq + 1, comma - eq - 1), text.substr(comma + 1)};
}

locate::ComparisonSet FromConverted(std::string name, formats::ConvertedDataSet data) {
  locate::ComparisonSet set;
  set.name = std::move(name);
  set.measurements = std::move(data.measurements);
  set.truth = Known(data.truth);
  return set;
}

locate::ComparisonSet ReadSet(const SetFiles& files) {
  locate::ComparisonSet set;
  set.name = files.name;
  RequireInputFiles({files.measurements, files.truth});
  set.measurements = formats::ReadMeasurements(fs::path(files.measurements));
  if (set.measurements.empty()) throw CommandError(files.measurements + ": no measurements");
  set.truth = Known(formats::ReadApTruth(fs::path(files.truth)));
  if (set.truth.empty()) throw CommandError(files.truth + ": no APs listed");
  return set;
}

// The sets found in data (each absent one named in notes), in a fixed order.
std::vector<locate::ComparisonSet> DiscoverSets(const fs::path& data,
                                                std::vector<std::string>& notes) {
  std::vector<locate::ComparisonSet> sets;
  std::error_code ec;
  const fs::path uji = data / "uji-ble";
  if (fs::is_directory(uji, ec)) {
    for (const char* zone : {"lib", "geo"})
      sets.push_back(FromConverted(std::string("uji-ble-") + zone, formats::ReadUjiBle(uji, zone)));
  } else {
    notes.push_back(fmt::format("skipped uji-ble lib and geo: {} absent", uji.string()));
  }
  const fs::path kolakowski = data / "kolakowski-ble";
  if (fs::is_directory(kolakowski, ec)) {
    sets.push_back(FromConverted("kolakowski-ble", formats::ReadKolakowskiBle(kolakowski)));
  } else {
    notes.push_back(fmt::format("skipped kolakowski-ble: {} absent", kolakowski.string()));
  }
  const fs::path wifi = data / "wifi-ap-dev";
  if (fs::is_directory(wifi, ec)) {
    const std::string suffix = ".meas.csv";
    std::vector<std::string> names;
    for (const fs::directory_entry& entry : fs::directory_iterator(wifi)) {
      const std::string file = entry.path().filename().string();
      if (entry.is_regular_file() && file.size() > suffix.size() &&
          file.compare(file.size() - suffix.size(), suffix.size(), suffix) == 0)
        names.push_back(file.substr(0, file.size() - suffix.size()));
    }
    std::sort(names.begin(), names.end());
    if (names.empty()) notes.push_back(fmt::format("{}: no *.meas.csv files", wifi.string()));
    for (const std::string& name : names) {
      const fs::path truth = wifi / (name + ".truth.csv");
      if (!fs::is_regular_file(truth, ec)) {
        notes.push_back(fmt::format("skipped {}: {} absent", name, truth.string()));
        continue;
      }
      sets.push_back(ReadSet({name, (wifi / (name + suffix)).string(), truth.string()}));
    }
  } else {
    notes.push_back(fmt::format("skipped wifi-ap-dev: {} absent", wifi.string()));
  }
  return sets;
}

// The simulated thesis office survey (§10.2), seed 2011 as `apmap simulate survey`.
locate::ComparisonSet SimulatedOffice() {
  locate::SurveySettings settings;
  settings.seed = 2011;
  locate::Survey survey = locate::SimulateSurvey(settings);
  locate::ComparisonSet set;
  set.name = "thesis-office-sim";
  set.simulation = true;
  set.measurements = std::move(survey.measurements);
  for (const locate::SurveyAp& ap : survey.aps) set.truth.push_back({ap.bssid, ap.x_m, ap.y_m});
  return set;
}

json ScoresJson(const locate::SetScores& set) {
  json methods = json::array();
  for (const locate::MethodScore& s : set.scores) {
    const locate::ApEvaluation& ev = s.evaluation;
    const std::optional<bool> won = locate::WinsSet(set, s.method);
    methods.push_back({{"method", locate::MethodName(s.method)},
                       {"baseline", locate::IsBaseline(s.method)},
                       {"estimated", ev.estimated},
                       {"missing", ev.missing},
                       {"median_m", NumberOrNull(ev.median_m)},
                       {"p90_m", NumberOrNull(ev.p90_m)},
                       {"max_m", NumberOrNull(ev.max_m)},
                       {"won", won ? json(*won) : json(nullptr)},
                       {"with_r95", ev.with_r95},
                       {"inside95_fraction", NumberOrNull(ev.inside95_fraction)},
                       {"median_r95_m", NumberOrNull(s.median_r95_m)},
                       {"time_s", s.time_s},
                       {"sorted_errors_m", ev.sorted_errors_m}});
  }
  return {{"name", set.name},
          {"simulation", set.simulation},
          {"transmitters", set.transmitters},
          {"better_baseline_median_m", NumberOrNull(locate::BetterBaselineMedian(set))},
          {"methods", methods}};
}

json PooledJson(const std::vector<locate::PooledScore>& pooled) {
  json out = json::array();
  for (const locate::PooledScore& p : pooled) {
    out.push_back({{"method", locate::MethodName(p.method)},
                   {"sets", p.sets},
                   {"transmitters", p.transmitters},
                   {"estimated", p.estimated},
                   {"median_m", NumberOrNull(p.median_m)},
                   {"p90_m", NumberOrNull(p.p90_m)},
                   {"sets_won", p.sets_won},
                   {"sets_compared", p.sets_compared},
                   {"with_r95", p.with_r95},
                   {"coverage", NumberOrNull(p.coverage)},
                   {"min_set_coverage", NumberOrNull(p.min_set_coverage)},
                   {"median_r95_m", NumberOrNull(p.median_r95_m)}});
  }
  return out;
}

void RunEval(const EvalOptions& o) {
  // The command line first (exit 2), then the files (exit 1).
  const std::vector<locate::Method> methods = ParseMethods(o.methods);
  std::vector<SetFiles> given;
  for (const std::string& text : o.sets) given.push_back(ParseSet(text));
  CommandFiles io{.input_folders = {o.data},
                  .outputs = {(fs::path(o.output) / "report.md").string()}};
  for (const SetFiles& set : given)
    io.inputs.insert(io.inputs.end(), {set.measurements, set.truth});
  RefuseToOverwriteInputs(io);

  std::vector<std::string> notes;
  std::vector<locate::ComparisonSet> sets = DiscoverSets(fs::path(o.data), notes);
  for (const std::string& note : notes) std::cerr << "apmap eval: " << note << '\n';
  for (const SetFiles& files : given) {
    for (const locate::ComparisonSet& s : sets) {
      if (s.name == files.name)
        throw CommandError(fmt::format("--set {}: a set of that name exists already", files.name),
                           2);
    }
    sets.push_back(ReadSet(files));
  }
  if (!o.no_sim) sets.push_back(SimulatedOffice());
  if (sets.empty())
    throw CommandError(
        fmt::format("no data set to evaluate (none in {}, no --set, --no-sim)", o.data));

  std::vector<locate::SetScores> scores;
  for (const locate::ComparisonSet& set : sets) {
    const auto start = std::chrono::steady_clock::now();
    scores.push_back(locate::CompareMethods(set, methods, o.threads));
    const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
    std::cerr << fmt::format(
        "apmap eval: {}: {} transmitters, {} measurements, {} methods, {:.1f} s\n", set.name,
        set.truth.size(), set.measurements.size(), methods.size(), took.count());
  }
  const formats::EvalReportFiles files =
      formats::WriteEvalReport(fs::path(o.output), scores, notes);
  for (const std::string& w : files.warnings) std::cerr << "apmap: warning: " << w << '\n';

  if (o.json) {
    json plots = json::array();
    for (const fs::path& p : files.plots) plots.push_back(p.string());
    json sets_json = json::array();
    for (const locate::SetScores& s : scores) sets_json.push_back(ScoresJson(s));
    PrintJson({{"sets", sets_json},
               {"pooled", PooledJson(locate::PoolSets(scores))},
               {"skipped", notes},
               {"report", files.report.string()},
               {"plots", plots}});
    return;
  }
  std::cout << formats::EvalReportMarkdown(scores, notes);
  std::cout << fmt::format("\nwrote {} and {} CDF plot{} in {}\n", files.report.string(),
                           files.plots.size(), files.plots.size() == 1 ? "" : "s", o.output);
}

}  // namespace

void RegisterEvalCommand(CLI::App& app) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "Run every AP-localisation method on every data set with known positions and write "
      "report.md (set x method: median, p90, won vs the baselines, 95 % coverage, median r95, "
      "time; pooled over the real sets) and one error-CDF plot per set");
  cmd->add_option("--data", o->data,
                  "folder with uji-ble/, kolakowski-ble/, wifi-ap-dev/NAME.{meas,truth}.csv "
                  "(default ../shared/data; absent sets are skipped)");
  cmd->add_option("--set", o->sets, "another set: NAME=MEASUREMENTS.csv,TRUTH.csv (repeatable)");
  cmd->add_option("--methods", o->methods,
                  "comma-separated method names (default: all; the two baselines are always "
                  "added)")
      ->delimiter(',');
  cmd->add_flag("--no-sim", o->no_sim, "leave out the simulated thesis office survey");
  cmd->add_option("--threads", o->threads, "worker threads per locate run (default: all cores)")
      ->check(InRange(0, 1024));
  cmd->add_option("-o,--output", o->output, "output folder (default eval-out)");
  cmd->add_flag("--json", o->json, "print one JSON document instead of the table");
  cmd->callback([o]() { RunEval(*o); });
}

}  // namespace apmap::cli
