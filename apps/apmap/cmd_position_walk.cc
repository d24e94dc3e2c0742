// apmap position: one phone log positioned with the AP map by the PDR + WiFi particle filter
// (issue 10; position/particle_filter.h, docs/position.md). Writes DIR/trajectory.csv and, with
// --floor-map, DIR/trajectory.png (the trajectory over the floor plan's walls).
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apmap/core/units.h"
#include "apmap/formats/aps/ap_map_file.h"
#include "apmap/formats/plots/plot.h"
#include "apmap/formats/site/floor_plan_file.h"
#include "apmap/formats/track/fused_trajectory_file.h"
#include "apmap/fusion/recorded_walk_fusion.h"
#include "cli_common.h"
#include "cli_limits.h"
#include "commands.h"
#include "filter_options.h"
#include "nav_options.h"

namespace apmap::cli {
namespace {

struct PositionOptions {
  std::string log;
  std::string aps;
  std::vector<double> start;
  std::optional<double> heading_deg;
  std::optional<int> floor;
  std::string floor_map;
  std::string out_dir;
  bool json = false;
  FilterOptions filter;
  NavOptions nav;
};

void PlotOverFloor(const std::vector<position::WallSegment>& walls,
                   const std::optional<formats::FloorImage>& floor_image,
                   const std::vector<position::FusedPoint>& points,
                   const std::vector<TruthPoint>& truth, const std::filesystem::path& image) {
  formats::PlotSpec spec;
  if (floor_image) {
    spec.background = formats::PlotBackground{floor_image->png, 0.0, 0.0, floor_image->size.width_m,
                                              floor_image->size.height_m};
  }
  spec.title = "apmap position: PDR + WiFi particle filter";
  spec.x_label = "x (m)";
  spec.y_label = "y (m)";
  spec.equal_axes = true;
  formats::PlotSeries wall_series{"walls", {}, {}, "lines lc rgb 'gray'"};
  for (const position::WallSegment& w : walls) {  // a NaN point breaks the line between walls
    wall_series.x.insert(wall_series.x.end(), {w.x0_m, w.x1_m, std::nan("")});
    wall_series.y.insert(wall_series.y.end(), {w.y0_m, w.y1_m, std::nan("")});
  }
  formats::PlotSeries fused{"fused trajectory", {}, {}, "lines lw 2 lc rgb 'blue'"};
  for (const position::FusedPoint& p : points) fused.x.push_back(p.x_m), fused.y.push_back(p.y_m);
  spec.series.push_back(std::move(wall_series));
  spec.series.push_back(std::move(fused));
  if (!truth.empty()) {
    formats::PlotSeries t{"ground truth", {}, {}, "linespoints lc rgb 'red' pt 7"};
    for (const TruthPoint& p : truth) t.x.push_back(p.x_m), t.y.push_back(p.y_m);
    spec.series.push_back(std::move(t));
  }
  const formats::PlotResult result = formats::WritePlot(spec, image);
  if (!result.written) {
    std::cerr << "apmap: warning: no plot: " << result.message << '\n';
  } else if (!result.message.empty()) {
    std::cerr << "apmap: warning: " << result.message << '\n';
  }
}

void RunPosition(const PositionOptions& o) {
  if (o.heading_deg && o.start.empty()) {
    throw CommandError("--heading needs --start (without --start the start is unknown)", 2);
  }
  const nav::NavigatorSettings nav_settings = o.nav.Settings();
  RequireInputFile(o.log);
  RequireInputFile(o.aps);
  if (!o.floor_map.empty()) RequireInputFile(o.floor_map);
  const std::filesystem::path dir = o.out_dir.empty() ? o.log + ".position" : o.out_dir;
  const std::filesystem::path csv = dir / "trajectory.csv", image = dir / "trajectory.png";
  RefuseToOverwriteInputs({.inputs = {o.log, o.aps, o.floor_map},
                           .outputs = {csv.string()},
                           .plots = {o.floor_map.empty() ? std::string() : image.string()}});
  const formats::SensorLog log = LoadLog(o.log);
  RequireHeadingInput(log, nav_settings);
  const position::ApMap map = formats::ReadApMap(o.aps);
  std::vector<position::WallSegment> wall_segments;
  std::optional<position::WallMap> walls;
  if (!o.floor_map.empty()) {
    wall_segments = formats::ReadFloorPlanWalls(o.floor_map);
    walls.emplace(wall_segments);
  }
  std::optional<fusion::FusionStart> start;
  if (!o.start.empty()) {
    start = fusion::FusionStart{o.start[0], o.start[1], DegToRad(o.heading_deg.value_or(0.0)),
                                o.floor.value_or(0)};
  }
  const std::vector<position::FusedPoint> points = fusion::FuseRecordedWalk(
      Streams(log), map, walls ? &*walls : nullptr, start, nav_settings, o.filter.Filter());
  std::filesystem::create_directories(dir);
  formats::WriteFusedTrajectory(csv, points);
  if (walls) {
    PlotOverFloor(wall_segments, formats::FindFloorImage(o.floor_map), points, log.truth, image);
  }
  const double final_r95_m = points.empty() ? std::nan("") : points.back().r95_m;
  if (o.json) {
    nlohmann::json j = {{"log", o.log},
                        {"trajectory", csv.string()},
                        {"points", points.size()},
                        {"start", start ? "known" : "unknown"},
                        {"walls", walls ? walls->size() : 0}};
    if (!points.empty()) {
      j["final"] = {{"t_s", points.back().t_s},
                    {"x_m", points.back().x_m},
                    {"y_m", points.back().y_m},
                    {"r95_m", final_r95_m}};
    }
    PrintJson(j);
    return;
  }
  std::cout << fmt::format("{}: {} points ({} start{}) -> {}\n", o.log, points.size(),
                           start ? "known" : "unknown",
                           walls ? fmt::format(", {} walls", walls->size()) : "", csv.string());
  if (!points.empty()) {
    std::cout << fmt::format("final: t {:.1f} s, ({:.2f}, {:.2f}) m, r95 {:.1f} m\n",
                             points.back().t_s, points.back().x_m, points.back().y_m, final_r95_m);
  }
}

}  // namespace

void RegisterPositionWalkCommand(CLI::App& app) {
  auto o = std::make_shared<PositionOptions>();
  CLI::App* cmd = app.add_subcommand(
      "position",
      "Position a phone log with an AP map: PDR steps + WiFi scans in a particle filter "
      "(docs/position.md)");
  cmd->add_option("LOG", o->log, "Phone log")->required()->check(CLI::ExistingPath);
  cmd->add_option("--aps", o->aps, "AP map (aps.csv of apmap locate)")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_option("--start", o->start, "Known start X,Y in local metres (default: unknown start)")
      ->delimiter(',')
      ->expected(2)
      ->check(InRange(-1e5, 1e5, "m"));
  cmd->add_option("--heading", o->heading_deg,
                  "Known start heading, degrees counter-clockwise from local north (with --start; "
                  "default 0)")
      ->check(InRange(-360.0, 360.0, "deg"));
  cmd->add_option("--floor", o->floor, "Start floor (with --start; maps with floor numbers)")
      ->check(InRange(-1000, 1000));
  cmd->add_option("--floor-map", o->floor_map,
                  "Floor plan GeoJSON (walls the walker does not cross; MS ILC geojson_map.json "
                  "with floor_info.json beside it)")
      ->check(CLI::ExistingPath);
  cmd->add_option("-o,--output-dir", o->out_dir, "Output folder (default: <log>.position)");
  o->filter.Add(*cmd);
  cmd->add_flag("--json", o->json, "Print one JSON document instead of the summary");
  o->nav.Add(*cmd);
  cmd->callback([o] { RunPosition(*o); });
}

}  // namespace apmap::cli
