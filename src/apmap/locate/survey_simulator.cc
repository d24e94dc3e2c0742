#include "apmap/locate/survey_simulator.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "apmap/radio/path_loss.h"

namespace apmap::locate {
namespace {

struct Point {
  double x, y;
};

// Corridor lattice of the walked area (rows and columns of the office landscape).
constexpr double kColumns[] = {97.0, 108.0, 118.0, 128.0, 138.0};
constexpr double kRows[] = {57.0, 65.0, 74.0, 82.0, 89.0};
constexpr Point kAtrium{92.0, 70.0};
constexpr double kAtriumRadius = 9.0;

struct RadioAp {
  const char* name;
  const char* bssid;
  Point p;
  double c_dbm, n;
  double obstructed_dir_rad;  // direction of the obstructed sector (from the AP)
  double extra_n;             // added to n inside ±60° of that direction
};

// Table 10.1 true positions; C and n scattered like Table 9.1.
constexpr RadioAp kAps[] = {
    {"AP1", "00:1a:1e:00:10:01", {104.0, 72.5}, -31.0, 3.3, 0.0, 1.2},  // walls to the east
    {"AP2", "00:1a:1e:00:10:02", {104.5, 86.0}, -30.0, 3.5, 0.0, 0.0},
    {"AP3", "00:1a:1e:00:10:03", {135.5, 58.0}, -33.0, 3.6, 0.0, 0.0},
    {"AP4", "00:1a:1e:00:10:04", {125.0, 91.0}, -29.0, 3.4, 0.0, 0.0},
    {"AP5", "00:1a:1e:00:10:05", {89.5, 53.5}, -27.0, 3.9, 0.0, 0.0},
    {"AP6", "00:1a:1e:00:10:06", {80.0, 70.0}, -28.0, 3.8, 0.0, 0.0},
};

double SegmentPointDistance(Point a, Point b, Point p) {
  const double vx = b.x - a.x, vy = b.y - a.y;
  const double len2 = vx * vx + vy * vy;
  const double t =
      len2 > 0.0 ? std::clamp(((p.x - a.x) * vx + (p.y - a.y) * vy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(a.x + t * vx - p.x, a.y + t * vy - p.y);
}

// Manhattan route along the lattice: along the start's row, then the target's column.
std::vector<Point> Route(Point from, Point to) { return {from, {to.x, from.y}, to}; }

}  // namespace

Survey SimulateSurvey(const SurveySettings& s) {
  Survey survey;
  for (const RadioAp& ap : kAps) survey.aps.push_back({ap.name, ap.bssid, ap.p.x, ap.p.y});
  std::mt19937 rng(s.seed);
  std::uniform_int_distribution<int> col(0, 4), row(0, 4);
  std::normal_distribution<double> unit(0.0, 1.0);
  const Point entrances[2] = {{kColumns[0], kRows[0]}, {kColumns[4], kRows[4]}};
  const Point interests[4] = {{kColumns[2], kRows[2]},   // coffee machine
                              {kColumns[4], kRows[1]},   // meeting room
                              {kColumns[1], kRows[4]},   // bathroom
                              {kColumns[3], kRows[0]}};  // printer
  std::vector<Point> desks;
  for (int k = 0; k < 9; ++k) {
    desks.push_back(
        {kColumns[static_cast<std::size_t>(col(rng))], kRows[static_cast<std::size_t>(row(rng))]});
  }
  double clock_s = 1.3e9;  // an arbitrary epoch (2011)
  for (int employee = 0; employee < 9; ++employee) {
    const Point entrance = entrances[employee % 2];
    const Point desk = desks[static_cast<std::size_t>(employee)];
    const Point interest = interests[static_cast<std::size_t>(employee) % 4];
    std::vector<Point> path = Route(entrance, desk);
    for (const auto& leg : {Route(desk, interest), Route(interest, desk)}) {
      path.insert(path.end(), leg.begin() + 1, leg.end());
    }
    for (int rep = 0; rep < s.repeats; ++rep) {
      ++survey.walks;
      const std::string device = rep == 0 ? "author-a" : "author-b";
      const double heading_error = s.heading_error_std_rad * unit(rng);
      const double scale = 1.0 + s.scale_error_std * unit(rng);
      const double speed = s.walk_speed_mps * (1.0 + 0.05 * unit(rng));
      double rw_x = 0.0, rw_y = 0.0;
      // Walk the polyline, scanning every scan_period_s.
      double t = 0.0, next_scan = s.scan_period_s *
                                  (0.5 + 0.5 * std::uniform_real_distribution<double>(0, 1)(rng));
      for (std::size_t seg = 0; seg + 1 < path.size(); ++seg) {
        const Point a = path[seg], b = path[seg + 1];
        const double len = std::hypot(b.x - a.x, b.y - a.y);
        const double seg_t = len / speed;
        while (next_scan <= t + seg_t) {
          const double f = len > 0.0 ? (next_scan - t) / seg_t : 0.0;
          const Point truth{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)};
          // Dead-reckoned position: rotated and scaled about the start, plus a random walk.
          rw_x += s.random_walk_mps * std::sqrt(s.scan_period_s) * unit(rng);
          rw_y += s.random_walk_mps * std::sqrt(s.scan_period_s) * unit(rng);
          const double ox = truth.x - entrance.x, oy = truth.y - entrance.y;
          const double ch = std::cos(heading_error), sh = std::sin(heading_error);
          Measurement m;
          m.x_m = entrance.x + scale * (ch * ox - sh * oy) + rw_x;
          m.y_m = entrance.y + scale * (sh * ox + ch * oy) + rw_y;
          const double d_start = std::hypot(m.x_m - entrance.x, m.y_m - entrance.y);
          m.e_m = std::max(-0.2398 + 0.0152 * next_scan + 0.1081 * d_start, 0.1);
          m.t_s = clock_s + next_scan;
          m.device = device;
          m.ssid = "office";
          m.freq_mhz = 2437.0;
          for (const RadioAp& ap : kAps) {
            const double d = std::max(std::hypot(truth.x - ap.p.x, truth.y - ap.p.y), 0.5);
            double n = ap.n;
            const double dir = std::atan2(truth.y - ap.p.y, truth.x - ap.p.x);
            if (ap.extra_n > 0.0 && std::cos(dir - ap.obstructed_dir_rad) > 0.5) n += ap.extra_n;
            if (SegmentPointDistance(ap.p, truth, kAtrium) < kAtriumRadius && d > 10.0) {
              n -= s.atrium_n_drop;
            }
            const radio::PathLossModel model{ap.c_dbm, n};
            const double rssi = std::round(model.RssiAtDistance(d) + s.shadowing_db * unit(rng));
            if (rssi < s.sensitivity_dbm) continue;
            m.bssid = ap.bssid;
            m.rssi_dbm = std::min(rssi, -1.0);
            survey.measurements.push_back(m);
          }
          next_scan += s.scan_period_s;
        }
        t += seg_t;
      }
      clock_s += t + 600.0;
    }
  }
  return survey;
}

}  // namespace apmap::locate
