// trajectory.csv of `apmap position` (issue 10): one row per filter output, header
// `t_s,x_m,y_m,floor,r95_m` (floor empty when the map has no floor numbers). Written atomically
// (file_io.h).
#pragma once

#include <filesystem>
#include <vector>

#include "apmap/position/fused_walk.h"

namespace apmap::formats {

void WriteFusedTrajectory(const std::filesystem::path& path,
                          const std::vector<position::FusedPoint>& points);

}  // namespace apmap::formats
