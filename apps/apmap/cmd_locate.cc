// apmap locate: the AP positions of measurement files (issue 4; docs/locate.md). Thin: parse,
// call locate::LocateAccessPoints, write with apmap::formats, print. The other AP commands are in
// cmd_aps.cc.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ap_common.h"
#include "apmap/formats/aps/ap_files.h"
#include "apmap/formats/aps/ap_geojson.h"
#include "apmap/formats/aps/ap_result_files.h"
#include "apmap/formats/plots/ap_heatmap.h"
#include "apmap/formats/plots/ap_result_heatmap.h"
#include "apmap/formats/text/geodetic_origin_text.h"
#include "apmap/locate/ap_locator.h"
#include "apmap/locate/grid_normalisation.h"
#include "cli_common.h"
#include "cli_limits.h"
#include "commands.h"

namespace apmap::cli {
namespace {

using nlohmann::json;

std::string FileSafe(std::string s) {
  std::replace(s.begin(), s.end(), ':', '-');
  return s;
}

void WriteApHeatmap(const locate::ApResult& r, locate::GridDomain domain,
                    const std::filesystem::path& path,
                    const std::optional<std::pair<double, double>>& truth) {
  if (r.grid.values.empty()) return;
  const formats::PlotResult res =
      formats::WriteHeatmap(formats::ApHeatmapSpec(r, domain, truth), path);
  if (!res.written) std::cerr << "apmap: warning: " << res.message << '\n';
}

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

void PrintSummary(const LocateOptions& o, const locate::LocateSummary& summary,
                  const std::vector<formats::ApRecord>& records) {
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
      "{} measurements from {} file(s); {} unusable (non-finite, beyond ±100 km or RSSI >= 0 dBm); "
      "{} _nomap "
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

void RunLocate(const LocateOptions& o) {
  std::vector<std::string> inputs = o.inputs;
  inputs.push_back(o.truth);
  RefuseToOverwriteInputs({.inputs = inputs, .outputs = {o.output, o.geojson}});
  std::size_t skipped_rows = 0;
  const std::string files = fmt::format("{}", fmt::join(o.inputs, ", "));
  MemoryNote memory("reading", files);
  locate::BssidReadings input = GroupMeasurementFiles(o.inputs, skipped_rows, memory);
  if (input.rows() == 0) throw CommandError("no measurements in " + files);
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
    const formats::GeodeticOriginParse parsed = formats::ParseGeodeticOrigin(o.origin);
    if (!parsed.origin) throw CommandError("--origin: " + parsed.error, 2);
    origin = parsed.origin;
  }
  std::map<std::string, std::pair<double, double>> truth;
  if (!o.truth.empty()) {
    RequireInputFile(o.truth);
    for (const formats::ApTruth& t : formats::ReadApTruth(std::filesystem::path(o.truth))) {
      truth[t.bssid] = {t.x_m, t.y_m};
    }
  }
  ProgressBar bar("locate", 1.0);
  memory.Set(fmt::format("locating the {} BSSIDs of", input.groups().size()), input.rows());
  const locate::LocateSummary summary =
      locate::LocateAccessPoints(std::move(input), s, [&bar](std::size_t done, std::size_t total) {
        bar.Update(static_cast<double>(done) / static_cast<double>(total));
      });
  bar.Finish();
  const std::vector<formats::ApRecord> records = formats::ToApRecords(summary.aps);
  if (!o.output.empty()) formats::WriteApEstimates(std::filesystem::path(o.output), records);
  if (!o.geojson.empty())
    formats::WriteApGeoJson(std::filesystem::path(o.geojson), records, origin);
  if (!o.heatmaps.empty()) {
    std::filesystem::create_directories(o.heatmaps);
    for (const locate::ApResult& r : summary.aps) {
      std::optional<std::pair<double, double>> t;
      if (auto it = truth.find(r.bssid); it != truth.end()) t = it->second;
      WriteApHeatmap(r,
                     s.method == locate::Method::kThesis ? locate::GridDomain::kProbability
                                                         : locate::GridDomain::kLogLikelihood,
                     std::filesystem::path(o.heatmaps) / (FileSafe(r.bssid) + ".png"), t);
    }
  }
  PrintSummary(o, summary, records);
}

}  // namespace

void RegisterLocateCommand(CLI::App& app) {
  auto o = std::make_shared<LocateOptions>();
  CLI::App* cmd =
      app.add_subcommand("locate", "Locate the APs of measurement files (all files are one input)");
  cmd->add_option("measurements", o->inputs, "measurement file(s)")
      ->required()
      ->check(CLI::ExistingPath);
  std::vector<std::string> names;
  for (locate::Method m : locate::AllMethods()) names.emplace_back(locate::MethodName(m));
  cmd->add_option("--method,-m", o->method,
                  fmt::format("{} (default: {})", fmt::join(names, " | "),
                              locate::MethodName(locate::kDefaultMethod)))
      ->check(CLI::IsMember(names));
  cmd->add_option("--C", o->c_dbm, "RSSI at 1 m for thesis/loglik, dBm (default -30)")
      ->check(InRange(-150.0, 0.0, "dBm"));
  cmd->add_option("--n", o->n, "path-loss exponent for thesis/loglik (default 3.75)")
      ->check(InRange(0.5, 10.0));
  cmd->add_option("--res", o->res_m, "grid cell size, m (default 0.5)")
      ->check(InRange(0.05, 100.0, "m"));
  cmd->add_option("--margin", o->margin_m, "grid margin around the measurements, m (default 30)")
      ->check(InRange(0.0, 1000.0, "m"));
  cmd->add_option("--heatmaps", o->heatmaps,
                  "write one PNG heatmap per AP into this folder (thesis, loglik, joint)");
  cmd->add_option("--truth", o->truth, "truth file, drawn on the heatmaps")
      ->check(CLI::ExistingPath);
  cmd->add_option("-o,--output", o->output, "aps.csv to write");
  cmd->add_option("--geojson", o->geojson, "GeoJSON file to write");
  cmd->add_option(
      "--origin", o->origin,
      "LAT,LON[,H] of the local frame origin (GeoJSON in WGS84): degrees, degrees, metres");
  cmd->add_option("--threads", o->threads, "worker threads (default: all cores)")
      ->check(InRange(0, 1024));
  cmd->add_flag("--negative-info", o->negative_info,
                "joint: also use where each AP was not heard (slower; docs/locate.md)");
  cmd->add_flag("--no-site-prior", o->no_site_prior,
                "joint: fit every AP's C alone (no prior from the other APs of the site)");
  cmd->add_flag("--json", o->json, "print one JSON document");
  cmd->callback([o]() { RunLocate(*o); });
}

}  // namespace apmap::cli
