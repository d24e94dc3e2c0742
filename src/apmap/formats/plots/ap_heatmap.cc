#include "apmap/formats/plots/ap_heatmap.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "apmap/formats/text/file_io.h"

namespace apmap::formats {
namespace {
std::string GnuplotString(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c != '\n' && c != '\r') out += c;
  }
  return out;
}
}  // namespace

PlotResult WriteHeatmap(const HeatmapSpec& spec, const std::filesystem::path& out) {
  const std::filesystem::path data_path = out.string() + ".dat";
  const std::filesystem::path script_path = out.string() + ".gp";
  const int step = std::max({1, (spec.nx + spec.max_cells_per_axis - 1) / spec.max_cells_per_axis,
                             (spec.ny + spec.max_cells_per_axis - 1) / spec.max_cells_per_axis});
  std::string data;
  // Block 0: the grid as x y value (blank line between rows for `with image`).
  for (int j = 0; j < spec.ny; j += step) {
    for (int i = 0; i < spec.nx; i += step) {
      double v = 0.0;
      for (int b = j; b < std::min(j + step, spec.ny); ++b) {
        for (int a = i; a < std::min(i + step, spec.nx); ++a) {
          v = std::max(v,
                       spec.values[static_cast<std::size_t>(b) * static_cast<std::size_t>(spec.nx) +
                                   static_cast<std::size_t>(a)]);
        }
      }
      fmt::format_to(std::back_inserter(data), "{:.3f} {:.3f} {:.5f}\n",
                     spec.x0_m + spec.res_m * (i + 0.5 * (step - 1)),
                     spec.y0_m + spec.res_m * (j + 0.5 * (step - 1)), v);
    }
    data += '\n';
  }
  data += "\n\n";
  for (std::size_t k = 0; k < spec.meas_x_m.size(); ++k) {
    fmt::format_to(std::back_inserter(data), "{:.3f} {:.3f}\n", spec.meas_x_m[k], spec.meas_y_m[k]);
  }
  data += "\n\n";
  fmt::format_to(std::back_inserter(data), "{} {}\n\n\n", spec.est_x_m, spec.est_y_m);
  if (spec.truth)
    fmt::format_to(std::back_inserter(data), "{} {}\n", spec.truth->first, spec.truth->second);
  WriteFileAtomically(data_path, [&](std::ostream& f) { f << data; });
  const double width = spec.res_m * spec.nx, height = spec.res_m * spec.ny;
  double bar = 10.0;
  while (bar * 5.0 < width) bar *= 2.0;
  const double bx = spec.x0_m + 0.05 * width, by = spec.y0_m + 0.05 * height;
  std::string script = fmt::format(
      "set terminal pngcairo size 900,800 font ',10'\n"
      "set output \"{}\"\n"
      "set title \"{}\"\n"
      "set xlabel 'x (m)'\nset ylabel 'y (m)'\n"
      "set size ratio -1\nset key outside bottom center horizontal\n"
      "set xrange [{}:{}]\nset yrange [{}:{}]\n"
      "set palette defined (0 'white', 0.5 'yellow', 0.8 'orange', 1 'red')\n"
      "set cbrange [0:1]\nset cblabel 'relative probability'\n"
      "set arrow from {},{} to {},{} nohead lw 4 lc rgb 'black' front\n"
      "set label \"{} m\" at {},{} front\n"
      "plot \"{}\" index 0 using 1:2:3 with image notitle, \\\n"
      "  '' index 1 using 1:2 with points pt 7 ps 0.3 lc rgb '#3060c0' title 'measurements', \\\n"
      "  '' index 2 using 1:2 with points pt 2 ps 2.5 lw 3 lc rgb 'black' title 'estimate'",
      GnuplotString(out.string()), GnuplotString(spec.title), spec.x0_m, spec.x0_m + width,
      spec.y0_m, spec.y0_m + height, bx, by, bx + bar, by, bar, bx, by + 0.03 * height,
      GnuplotString(data_path.string()));
  if (spec.truth) {
    script +=
        ", \\\n  '' index 3 using 1:2 with points pt 6 ps 2.5 lw 3 lc rgb '#008000' title 'truth'";
  }
  script += "\n";
  WriteFileAtomically(script_path, [&](std::ostream& f) { f << script; });
  return RunGnuplot(script_path, out);
}

}  // namespace apmap::formats
