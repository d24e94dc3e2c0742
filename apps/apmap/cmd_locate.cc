// AP localisation commands (issue 4): fit-pathloss, locate, eval-aps, convert, and
// `simulate survey`. Thin: parse, call apmap::radio / apmap::locate / apmap::formats, print.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "apmap/formats/ap_files.h"
#include "apmap/formats/ap_geojson.h"
#include "apmap/formats/ap_heatmap.h"
#include "apmap/formats/ble_datasets.h"
#include "apmap/formats/measurement_file.h"
#include "apmap/formats/plot.h"
#include "apmap/locate/ap_evaluation.h"
#include "apmap/locate/ap_locator.h"
#include "apmap/locate/survey_simulator.h"
#include "apmap/radio/path_loss.h"
#include "cli_common.h"
#include "commands.h"

namespace apmap::cli {
namespace {

using nlohmann::json;

json NumberOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string Fixed(double v, int digits = 1) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : std::string("-");
}

std::vector<Measurement> ReadAll(const std::vector<std::string>& paths,
                                 std::size_t& unusable_rows) {
  std::vector<Measurement> all;
  unusable_rows = 0;
  for (const std::string& p : paths) {
    formats::ParseReport report;
    std::vector<Measurement> part = formats::ReadMeasurements(std::filesystem::path(p), &report);
    unusable_rows += report.SkippedTotal();
    all.insert(all.end(), std::make_move_iterator(part.begin()),
               std::make_move_iterator(part.end()));
  }
  return all;
}

formats::ApRecord ToRecord(const locate::ApResult& r) {
  formats::ApRecord rec;
  rec.bssid = r.bssid;
  rec.ssid = r.ssid;
  rec.floor = r.floor;
  rec.has_floor = r.has_floor;
  if (r.has_position) {
    rec.x_m = r.x_m;
    rec.y_m = r.y_m;
  }
  rec.method = r.method;
  rec.a_m2 = r.a_m2;
  rec.area95_m2 = r.area95_m2;
  rec.r95_m = r.r95_m;
  rec.n_meas = r.n_meas;
  rec.flags = locate::FlagsToString(r.flags);
  rec.c_dbm = r.c_dbm;
  rec.n = r.n;
  rec.note = r.note;
  return rec;
}

std::string FileSafe(std::string s) {
  std::replace(s.begin(), s.end(), ':', '-');
  return s;
}

// Normalised heatmap of one AP (1 at the best cell).
void WriteApHeatmap(const locate::ApResult& r, bool log_domain, const std::filesystem::path& path,
                    const std::optional<std::pair<double, double>>& truth) {
  const locate::Grid& g = r.grid;
  if (g.values.empty()) return;
  formats::HeatmapSpec spec;
  spec.title = fmt::format("{} {} ({})", r.bssid, r.ssid, r.method);
  spec.x0_m = g.spec.x0_m;
  spec.y0_m = g.spec.y0_m;
  spec.res_m = g.spec.res_m;
  spec.nx = g.spec.nx;
  spec.ny = g.spec.ny;
  const double vmax = *std::max_element(g.values.begin(), g.values.end());
  spec.values.reserve(g.values.size());
  for (double v : g.values) {
    spec.values.push_back(log_domain ? std::exp(v - vmax) : (vmax > 0.0 ? v / vmax : 0.0));
  }
  for (const Measurement& m : r.used) {
    spec.meas_x_m.push_back(m.x_m);
    spec.meas_y_m.push_back(m.y_m);
  }
  spec.est_x_m = r.x_m;
  spec.est_y_m = r.y_m;
  spec.truth = truth;
  const formats::PlotResult res = formats::WriteHeatmap(spec, path);
  if (!res.written) std::cerr << "apmap: warning: " << res.message << '\n';
}

// --- locate ----------------------------------------------------------------------------------

struct LocateOptions {
  std::vector<std::string> inputs;
  std::string method = std::string(locate::MethodName(locate::kDefaultMethod));
  std::optional<double> c_dbm, n;
  double res_m = 0.5, margin_m = 30.0;
  std::string heatmaps, truth, output, geojson, origin;
  int threads = 0;
  bool json = false;
  bool negative_info = false, no_site_prior = false;
};

void RunLocate(const LocateOptions& o) {
  std::size_t skipped_rows = 0;
  const std::vector<Measurement> meas = ReadAll(o.inputs, skipped_rows);
  if (meas.empty())
    throw CommandError("no measurements in " + fmt::format("{}", fmt::join(o.inputs, ", ")));
  locate::LocateSettings s;
  s.method = *locate::MethodFromName(o.method);
  if (o.c_dbm) s.grid.rings.model.c_dbm = *o.c_dbm;
  if (o.n) s.grid.rings.model.n = *o.n;
  s.grid.res_m = s.joint.res_m = o.res_m;
  s.grid.margin_m = s.joint.margin_m = o.margin_m;
  s.threads = o.threads;
  s.keep_grids = !o.heatmaps.empty();
  if (s.keep_grids && s.method != locate::Method::kThesis &&
      s.method != locate::Method::kLogLikelihood && s.method != locate::Method::kJoint) {
    throw CommandError("--heatmaps: --method " + o.method +
                           " has no probability grid; use thesis, loglik or joint",
                       2);
  }
  s.joint.negative_information = o.negative_info;
  s.site_prior = !o.no_site_prior;
  try {
    s.Validate();
  } catch (const std::invalid_argument& e) {
    throw CommandError(e.what(), 2);
  }
  std::optional<formats::GeodeticOrigin> origin;
  if (!o.origin.empty()) {
    formats::GeodeticOrigin g;
    char comma1 = 0, comma2 = 0;
    std::istringstream in(o.origin);
    in >> g.latitude_deg >> comma1 >> g.longitude_deg;
    if (!in || comma1 != ',') throw CommandError("--origin: expected LAT,LON[,H]", 2);
    if (in >> comma2 >> g.height_m; comma2 != 0 && comma2 != ',') {
      throw CommandError("--origin: expected LAT,LON[,H]", 2);
    }
    origin = g;
  }
  std::map<std::string, std::pair<double, double>> truth;
  if (!o.truth.empty()) {
    for (const formats::ApTruth& t : formats::ReadApTruth(std::filesystem::path(o.truth))) {
      truth[t.bssid] = {t.x_m, t.y_m};
    }
  }
  ProgressBar bar("locate", 1.0);
  const locate::LocateSummary summary =
      locate::LocateAccessPoints(meas, s, [&bar](std::size_t done, std::size_t total) {
        bar.Update(static_cast<double>(done) / static_cast<double>(total));
      });
  bar.Finish();
  std::vector<formats::ApRecord> records;
  for (const locate::ApResult& r : summary.aps) records.push_back(ToRecord(r));
  if (!o.output.empty()) formats::WriteApEstimates(std::filesystem::path(o.output), records);
  if (!o.geojson.empty())
    formats::WriteApGeoJson(std::filesystem::path(o.geojson), records, origin);
  if (!o.heatmaps.empty()) {
    std::filesystem::create_directories(o.heatmaps);
    for (const locate::ApResult& r : summary.aps) {
      std::optional<std::pair<double, double>> t;
      if (auto it = truth.find(r.bssid); it != truth.end()) t = it->second;
      WriteApHeatmap(r, s.method != locate::Method::kThesis,
                     std::filesystem::path(o.heatmaps) / (FileSafe(r.bssid) + ".png"), t);
    }
  }
  std::size_t positioned = 0, flagged = 0;
  for (const auto& r : records) {
    positioned += r.has_position() ? 1 : 0;
    flagged += r.flags.empty() ? 0 : 1;
  }
  if (o.json) {
    json aps = json::array();
    for (const auto& r : records) aps.push_back(formats::ApRecordJson(r));
    PrintJson({{"method", o.method},
               {"measurements", summary.measurements_in},
               {"measurements_unusable", summary.measurements_unusable},
               {"aps_nomap_skipped", summary.aps_nomap},
               {"aps", aps}});
    return;
  }
  std::cout << fmt::format(
      "{} measurements from {} file(s); {} unusable (non-finite or RSSI >= 0 dBm); {} _nomap "
      "AP(s) skipped\n{} APs located with --method {} ({} positioned, {} flagged)\n",
      summary.measurements_in, o.inputs.size(), summary.measurements_unusable, summary.aps_nomap,
      records.size(), o.method, positioned, flagged);
  const std::size_t shown = std::min<std::size_t>(records.size(), 40);
  if (shown > 0) {
    std::cout << fmt::format("{:<18} {:<16} {:>9} {:>9} {:>9} {:>8} {:>7} {:>6}  {}\n", "bssid",
                             "ssid", "x_m", "y_m", "method", "A_m2", "r95_m", "n", "flags");
  }
  for (std::size_t k = 0; k < shown; ++k) {
    const auto& r = records[k];
    std::cout << fmt::format("{:<18} {:<16.16} {:>9} {:>9} {:>9} {:>8} {:>7} {:>6}  {}\n", r.bssid,
                             r.ssid, Fixed(r.x_m), Fixed(r.y_m), r.method, Fixed(r.a_m2, 1),
                             Fixed(r.r95_m), r.n_meas, r.flags);
  }
  if (records.size() > shown) std::cout << "... (" << records.size() - shown << " more)\n";
  if (!o.output.empty()) std::cout << "wrote " << o.output << '\n';
}

// --- eval-aps --------------------------------------------------------------------------------

locate::ApEvaluation Evaluate(const std::vector<formats::ApRecord>& est,
                              const std::vector<formats::ApTruth>& truth) {
  std::vector<locate::EstimatedAp> e;
  for (const auto& r : est) e.push_back({r.bssid, r.x_m, r.y_m, r.a_m2, r.area95_m2, r.r95_m});
  std::vector<locate::KnownAp> t;
  for (const auto& k : truth) t.push_back({k.bssid, k.x_m, k.y_m});
  return locate::EvaluateAps(e, t);
}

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

// --- fit-pathloss ----------------------------------------------------------------------------

void RunFitPathLoss(const std::vector<std::string>& inputs, const std::string& truth_path,
                    const std::string& plot, bool as_json) {
  std::size_t skipped = 0;
  const std::vector<Measurement> meas = ReadAll(inputs, skipped);
  std::map<std::string, formats::ApTruth> truth;
  for (auto& t : formats::ReadApTruth(std::filesystem::path(truth_path))) truth[t.bssid] = t;
  std::map<std::string, std::pair<std::vector<double>, std::vector<double>>> pairs;
  std::vector<double> all_d, all_r;
  for (const Measurement& m : meas) {
    const auto it = truth.find(m.bssid);
    if (it == truth.end() || !locate::IsUsableMeasurement(m)) continue;
    const double d = std::hypot(m.x_m - it->second.x_m, m.y_m - it->second.y_m);
    if (!(d > 0.0)) continue;
    pairs[m.bssid].first.push_back(d);
    pairs[m.bssid].second.push_back(m.rssi_dbm);
    all_d.push_back(d);
    all_r.push_back(m.rssi_dbm);
  }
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
  for (const auto& [bssid, p] : pairs) emit(bssid, radio::FitPathLoss(p.first, p.second));
  const radio::PathLossFit pooled = radio::FitPathLoss(all_d, all_r);
  emit("pooled", pooled);
  if (!plot.empty()) {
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
  if (as_json) PrintJson({{"fits", rows}});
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
    std::vector<locate::EstimatedAp> est;
    for (const auto& r : sum.aps)
      est.push_back({r.bssid, r.x_m, r.y_m, r.a_m2, r.area95_m2, r.r95_m});
    const locate::ApEvaluation ev = locate::EvaluateAps(est, known);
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

void RegisterLocateCommands(CLI::App& app, CLI::App& simulate) {
  // fit-pathloss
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
        ->check(CLI::ExistingFile);
    cmd->add_option("--truth,-t", *truth, "truth file bssid,x_m,y_m,floor")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--plot", *plot, "PNG of RSSI against log10 d with the pooled fit");
    cmd->add_flag("--json", *as_json, "print one JSON document");
    cmd->callback([=]() { RunFitPathLoss(*inputs, *truth, *plot, *as_json); });
  }
  // locate
  {
    auto o = std::make_shared<LocateOptions>();
    CLI::App* cmd = app.add_subcommand(
        "locate", "Locate the APs of measurement files (all files are one input)");
    cmd->add_option("measurements", o->inputs, "measurement file(s)")
        ->required()
        ->check(CLI::ExistingFile);
    std::vector<std::string> names;
    for (locate::Method m : locate::AllMethods()) names.emplace_back(locate::MethodName(m));
    cmd->add_option("--method,-m", o->method,
                    fmt::format("{} (default: {})", fmt::join(names, " | "),
                                locate::MethodName(locate::kDefaultMethod)))
        ->check(CLI::IsMember(names));
    cmd->add_option("--C", o->c_dbm, "RSSI at 1 m for thesis/loglik, dBm (default -30)");
    cmd->add_option("--n", o->n, "path-loss exponent for thesis/loglik (default 3.75)");
    cmd->add_option("--res", o->res_m, "grid cell size, m (default 0.5)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--margin", o->margin_m, "grid margin around the measurements, m (default 30)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--heatmaps", o->heatmaps,
                    "write one PNG heatmap per AP into this folder (thesis, loglik, joint)");
    cmd->add_option("--truth", o->truth, "truth file, drawn on the heatmaps")
        ->check(CLI::ExistingFile);
    cmd->add_option("-o,--output", o->output, "aps.csv to write");
    cmd->add_option("--geojson", o->geojson, "GeoJSON file to write");
    cmd->add_option("--origin", o->origin,
                    "LAT,LON[,H] of the local frame origin (GeoJSON in WGS84)");
    cmd->add_option("--threads", o->threads, "worker threads (default: all cores)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_flag("--negative-info", o->negative_info,
                  "joint: also use where each AP was not heard (slower; docs/locate.md)");
    cmd->add_flag("--no-site-prior", o->no_site_prior,
                  "joint: fit every AP's C alone (no prior from the other APs of the site)");
    cmd->add_flag("--json", o->json, "print one JSON document");
    cmd->callback([o]() { RunLocate(*o); });
  }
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
        ->check(CLI::ExistingFile);
    cmd->add_option("truth", *truth, "truth file bssid,x_m,y_m,floor")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--plot", *plot, "CDF plot of the errors (PNG; needs gnuplot)");
    cmd->add_flag("--json", *as_json, "print one JSON document");
    cmd->callback([=]() {
      const auto records = formats::ReadApEstimates(std::filesystem::path(*est));
      const auto known = formats::ReadApTruth(std::filesystem::path(*truth));
      if (known.empty()) throw CommandError(*truth + ": no APs listed");
      const locate::ApEvaluation ev = Evaluate(records, known);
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
