// The trajectory CSV that `apmap track` writes: the dead-reckoned path of the phone, one row per
// estimate (a step, or any time the navigator reports a position),
//
//   t_s,x_m,y_m,heading_rad,e_m,steps
//   0,0,0,0,0,0
//   0.62,0.0,0.71,0,0.11,1
//
// t_s: s, the log's time base (since log start, or Unix time when the log had it — whatever
// the caller uses for its measurements); x_m, y_m: position in the local frame (docs/notation.md),
// m; heading_rad: heading in the local frame, rad, counter-clockwise from local north (the
// y axis; thesis §8.1, a step moves by l·(−sin α, cos α)), wrapped to (−π, π]; e_m: estimated
// position error ≥ 0, m (thesis §8.4); steps: cumulative step count (integer ≥ 0). The reader
// matches columns by name (extra columns ignored) and fails with file:line for a non-finite number,
// e_m < 0 or a bad step count.
#pragma once

#include <filesystem>
#include <istream>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "apmap/formats/text/parse_error.h"

namespace apmap::formats {

struct TrajectoryRow {
  double t_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  double e_m = 0.0;
  long steps = 0;
};

inline constexpr std::string_view kTrajectoryHeader = "t_s,x_m,y_m,heading_rad,e_m,steps";

void WriteTrajectoryCsv(std::ostream& out, const std::vector<TrajectoryRow>& rows);
void WriteTrajectoryCsv(const std::filesystem::path& path, const std::vector<TrajectoryRow>& rows);

std::vector<TrajectoryRow> ReadTrajectoryCsv(std::istream& in, const std::string& name,
                                             ParseReport* report = nullptr);
std::vector<TrajectoryRow> ReadTrajectoryCsv(const std::filesystem::path& path,
                                             ParseReport* report = nullptr);

}  // namespace apmap::formats
