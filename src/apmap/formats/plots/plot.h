// Line and scatter plots as PNG (or SVG) through gnuplot, a Debian package (gnuplot-nox).
//
// The plot's data and script are written next to the image (<out>.dat, <out>.gp) so a user can
// restyle it; gnuplot is then run on the script. A missing gnuplot is not an error of the
// command that asked for the plot: WritePlot reports it and the caller prints a warning.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace apmap::formats {

struct PlotSeries {
  std::string title;
  std::vector<double> x;
  std::vector<double> y;
  std::string style = "lines";  // gnuplot style: "lines", "points", "linespoints", ...
};

// A PNG drawn under the series, its pixels spanning [x0_m, x1_m] × [y0_m, y1_m] in the plot's
// units (a floor image under a trajectory). Not a PNG, or unreadable: left out, with the
// reason in PlotResult::message (the plot is still drawn).
struct PlotBackground {
  std::filesystem::path png;
  double x0_m = 0.0, y0_m = 0.0, x1_m = 0.0, y1_m = 0.0;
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
  std::optional<PlotBackground> background;
};

struct PlotResult {
  bool written = false;  // the image exists
  std::string message;   // why not, when not written
};

// Runs gnuplot on a script that writes image (used by every plot of apmap, including the ones
// with scripts of their own: heatmaps, Allan deviation). written = false, with the reason,
// when gnuplot is missing or fails; never throws.
PlotResult RunGnuplot(const std::filesystem::path& script, const std::filesystem::path& image);

// The width and height in pixels of a PNG file (its IHDR chunk), each in [1, 2^20]; nullopt
// when the file is not a readable PNG. PngSizeOfHeader: the same from the file's first bytes
// (any number; fewer than 24 is nullopt).
std::optional<std::pair<int, int>> PngSize(const std::filesystem::path& png);
std::optional<std::pair<int, int>> PngSizeOfHeader(std::span<const unsigned char> head);

// Writes <out>.dat and <out>.gp, then runs gnuplot to produce out (.png or .svg by extension).
// Throws std::runtime_error only when the data or script file cannot be written.
PlotResult WritePlot(const PlotSpec& spec, const std::filesystem::path& out);

}  // namespace apmap::formats
