#include "apmap/formats/plot.h"

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace apmap::formats {
namespace {

std::string Quote(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string ShellQuote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

}  // namespace

PlotResult WritePlot(const PlotSpec& spec, const std::filesystem::path& out) {
  const std::filesystem::path data_path = out.string() + ".dat";
  const std::filesystem::path script_path = out.string() + ".gp";
  {
    std::ofstream data(data_path);
    if (!data) throw std::runtime_error("cannot write " + data_path.string());
    // One gnuplot data block per series, separated by two blank lines (addressed by index).
    for (const auto& series : spec.series) {
      data << "# " << series.title << '\n';
      const std::size_t n = std::min(series.x.size(), series.y.size());
      for (std::size_t i = 0; i < n; ++i)
        data << fmt::format("{:.9g} {:.9g}\n", series.x[i], series.y[i]);
      data << "\n\n";
    }
  }
  {
    std::ofstream script(script_path);
    if (!script) throw std::runtime_error("cannot write " + script_path.string());
    const bool svg = out.extension() == ".svg";
    script << fmt::format("set terminal {} size {},{}\n", svg ? "svg" : "pngcairo", spec.width_px,
                          spec.height_px);
    script << "set output " << Quote(out.string()) << '\n';
    script << "set title " << Quote(spec.title) << " noenhanced\n";
    script << "set xlabel " << Quote(spec.x_label) << " noenhanced\n";
    script << "set ylabel " << Quote(spec.y_label) << " noenhanced\n";
    script << "set grid\nset key outside bottom center horizontal noenhanced\n";
    if (spec.log_x) script << "set logscale x\nset format x '10^{%T}'\n";
    if (spec.log_y) script << "set logscale y\nset format y '10^{%T}'\n";
    if (spec.equal_axes) script << "set size ratio -1\n";
    script << "plot ";
    for (std::size_t i = 0; i < spec.series.size(); ++i) {
      if (i > 0) script << ", \\\n     ";
      script << Quote(data_path.string()) << " index " << i << " using 1:2 with "
             << spec.series[i].style << " title " << Quote(spec.series[i].title);
    }
    script << '\n';
  }
  return RunGnuplot(script_path, out);
}

PlotResult RunGnuplot(const std::filesystem::path& script, const std::filesystem::path& image) {
  PlotResult result;
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    result.message =
        "gnuplot not found (apt-get install gnuplot-nox); wrote " + script.string() + " only";
    return result;
  }
  const std::string command = "gnuplot " + ShellQuote(script.string()) + " 2>/dev/null";
  if (std::system(command.c_str()) != 0 || !std::filesystem::exists(image)) {
    result.message = "gnuplot failed on " + script.string();
    return result;
  }
  result.written = true;
  return result;
}

}  // namespace apmap::formats
