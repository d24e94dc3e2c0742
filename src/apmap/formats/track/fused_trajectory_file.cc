#include "apmap/formats/track/fused_trajectory_file.h"

#include <fmt/format.h>

#include <ostream>

#include "apmap/formats/text/file_io.h"

namespace apmap::formats {

void WriteFusedTrajectory(const std::filesystem::path& path,
                          const std::vector<position::FusedPoint>& points) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    out << "t_s,x_m,y_m,floor,r95_m\n";
    for (const position::FusedPoint& p : points) {
      out << fmt::format("{:.3f},{:.3f},{:.3f},{},{:.3f}\n", p.t_s, p.x_m, p.y_m,
                         p.has_floor ? fmt::format("{}", p.floor) : std::string(), p.r95_m);
    }
  });
}

}  // namespace apmap::formats
