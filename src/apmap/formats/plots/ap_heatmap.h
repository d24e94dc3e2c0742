// AP heatmaps as PNG through gnuplot, like thesis Figures 10.3/10.4: the normalised grid
// (1 = most likely cell) in a white → yellow → red colour map, the measurement positions, the
// estimate, the truth when known, a 10 m (or larger) scale bar and a legend.
//
// gnuplot (Debian gnuplot-nox, already an apmap dependency) is used rather than libpng
// because the figure needs text — legend, axis labels, scale-bar label — which raw PNG
// writing would need a font renderer for. As with formats/plots/plot.h the data (<out>.dat) and
// script (<out>.gp) stay next to the image, and a missing gnuplot is reported, not thrown.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "apmap/formats/plots/plot.h"

namespace apmap::formats {

struct HeatmapSpec {
  std::string title;
  double x0_m = 0.0, y0_m = 0.0, res_m = 1.0;  // cell (0, 0) centre and cell size
  int nx = 0, ny = 0;
  std::vector<double> values;  // row-major, normalised to [0, 1]
  std::vector<double> meas_x_m, meas_y_m;
  double est_x_m = 0.0, est_y_m = 0.0;
  std::optional<std::pair<double, double>> truth;
  int max_cells_per_axis = 300;  // coarser cells (max over blocks) beyond this
};

// Throws std::runtime_error only when the data or script file cannot be written.
PlotResult WriteHeatmap(const HeatmapSpec& spec, const std::filesystem::path& out);

}  // namespace apmap::formats
