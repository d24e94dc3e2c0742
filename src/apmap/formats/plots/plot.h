// Line and scatter plots as PNG (or SVG) through gnuplot, a Debian package (gnuplot-nox).
//
// The plot's data and script are written next to the image (<out>.dat, <out>.gp) so a user can
// restyle it; gnuplot is then run on the script. A missing gnuplot is not an error of the
// command that asked for the plot: WritePlot reports it and the caller prints a warning.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace apmap::formats {

struct PlotSeries {
  std::string title;
  std::vector<double> x;
  std::vector<double> y;
  std::string style = "lines";  // gnuplot style: "lines", "points", "linespoints", ...
};

struct PlotSpec {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_x = false;
  bool log_y = false;
  bool equal_axes = false;  // same scale on x and y (maps, trajectories)
  int width_px = 900;
  int height_px = 700;
  std::vector<PlotSeries> series;
};

struct PlotResult {
  bool written = false;  // the image exists
  std::string message;   // why not, when not written
};

// Runs gnuplot on a script that writes image (used by every plot of apmap, including the ones
// with scripts of their own: heatmaps, Allan deviation). written = false, with the reason,
// when gnuplot is missing or fails; never throws.
PlotResult RunGnuplot(const std::filesystem::path& script, const std::filesystem::path& image);

// Writes <out>.dat and <out>.gp, then runs gnuplot to produce out (.png or .svg by extension).
// Throws std::runtime_error only when the data or script file cannot be written.
PlotResult WritePlot(const PlotSpec& spec, const std::filesystem::path& out);

}  // namespace apmap::formats
