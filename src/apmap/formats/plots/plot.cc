#include "apmap/formats/plots/plot.h"

#include <fmt/format.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "apmap/formats/text/file_io.h"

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

std::optional<std::pair<int, int>> PngSizeOfHeader(std::span<const unsigned char> head) {
  // The 8-byte signature, then the IHDR chunk: length (4), "IHDR", width (4), height (4),
  // big-endian (PNG specification, ISO/IEC 15948 §5.2, §11.2.2).
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static constexpr unsigned char kIhdr[4] = {'I', 'H', 'D', 'R'};
  if (head.size() < 24 || !std::equal(kSignature, kSignature + 8, head.begin()) ||
      !std::equal(kIhdr, kIhdr + 4, head.begin() + 12)) {
    return std::nullopt;
  }
  const auto be32 = [&](std::size_t at) {
    return (static_cast<std::uint32_t>(head[at]) << 24) |
           (static_cast<std::uint32_t>(head[at + 1]) << 16) |
           (static_cast<std::uint32_t>(head[at + 2]) << 8) |
           static_cast<std::uint32_t>(head[at + 3]);
  };
  const std::uint32_t w = be32(16), h = be32(20);
  if (w == 0 || h == 0 || w > (1u << 20) || h > (1u << 20)) return std::nullopt;
  return std::pair<int, int>{static_cast<int>(w), static_cast<int>(h)};
}

std::optional<std::pair<int, int>> PngSize(const std::filesystem::path& png) {
  unsigned char head[24] = {};
  std::ifstream in(png, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(head), sizeof head)) return std::nullopt;
  return PngSizeOfHeader(head);
}

PlotResult WritePlot(const PlotSpec& spec, const std::filesystem::path& out) {
  const std::filesystem::path data_path = out.string() + ".dat";
  const std::filesystem::path script_path = out.string() + ".gp";
  WriteFileAtomically(data_path, [&](std::ostream& data) {
    // One gnuplot data block per series, separated by two blank lines (addressed by index).
    for (const auto& series : spec.series) {
      data << "# " << series.title << '\n';
      const std::size_t n = std::min(series.x.size(), series.y.size());
      for (std::size_t i = 0; i < n; ++i)
        data << fmt::format("{:.9g} {:.9g}\n", series.x[i], series.y[i]);
      data << "\n\n";
    }
  });
  std::string background, background_note;
  if (spec.background) {
    const PlotBackground& b = *spec.background;
    const auto pixels = PngSize(b.png);
    if (pixels && b.x1_m > b.x0_m && b.y1_m > b.y0_m && std::isfinite(b.x1_m + b.y1_m)) {
      // gnuplot's png reader puts the first pixel at origin and rows upwards as the image shows.
      background = fmt::format(
          "{} binary filetype=png dx={:.9g} dy={:.9g} origin=({:.9g},{:.9g}) with rgbalpha "
          "notitle",
          Quote(b.png.string()), (b.x1_m - b.x0_m) / pixels->first,
          (b.y1_m - b.y0_m) / pixels->second, b.x0_m, b.y0_m);
    } else {
      background_note = "background " + b.png.string() + " left out (not a PNG or no extent)";
    }
  }
  WriteFileAtomically(script_path, [&](std::ostream& script) {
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
    if (!background.empty()) script << background << (spec.series.empty() ? "" : ", \\\n     ");
    for (std::size_t i = 0; i < spec.series.size(); ++i) {
      if (i > 0) script << ", \\\n     ";
      script << Quote(data_path.string()) << " index " << i << " using 1:2 with "
             << spec.series[i].style << " title " << Quote(spec.series[i].title);
    }
    script << '\n';
  });
  PlotResult result = RunGnuplot(script_path, out);
  if (!background_note.empty()) {
    result.message += (result.message.empty() ? "" : "; ") + background_note;
  }
  return result;
}

PlotResult RunGnuplot(const std::filesystem::path& script, const std::filesystem::path& image) {
  PlotResult result;
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    result.message =
        "gnuplot not found (apt-get install gnuplot-nox); wrote " + script.string() + " only";
    return result;
  }
  // The script's own "set output" line is replaced by a bare one (gnuplot then draws on its
  // stdout), and the image is written atomically from that stream: a failed gnuplot leaves the
  // old image as it was.
  std::string text;
  {
    std::ifstream in(script, std::ios::binary);
    std::ostringstream all;
    all << in.rdbuf();
    text = all.str();
  }
  std::size_t output_line = text.rfind("\nset output ");
  output_line = text.starts_with("set output ")    ? 0
                : output_line == std::string::npos ? output_line
                                                   : output_line + 1;
  if (output_line == std::string::npos) {
    result.message = script.string() + " has no 'set output' line";
    return result;
  }
  const std::size_t line_end = text.find('\n', output_line);
  text.replace(output_line,
               line_end == std::string::npos ? std::string::npos : line_end - output_line,
               "set output");
  try {
    std::string scratch_pattern =
        (std::filesystem::temp_directory_path() / "apmap-gnuplot-XXXXXX").string();
    const int fd = ::mkstemp(scratch_pattern.data());
    if (fd < 0) throw std::runtime_error("cannot create a scratch script");
    const std::filesystem::path scratch = scratch_pattern;
    struct RemoveScratch {
      std::filesystem::path path;
      ~RemoveScratch() {
        std::error_code ec;
        std::filesystem::remove(path, ec);
      }
    } remove_scratch{scratch};
    ::close(fd);
    {
      std::ofstream out(scratch, std::ios::binary | std::ios::trunc);
      out << text;
      if (!out.flush()) throw std::runtime_error("cannot write a scratch script");
    }
    const std::string command = "gnuplot " + ShellQuote(scratch.string()) + " 2>/dev/null";
    WriteFileAtomically(image, [&](std::ostream& out) {
      FILE* pipe = ::popen(command.c_str(), "r");
      if (pipe == nullptr) throw std::runtime_error("cannot start gnuplot");
      std::size_t total = 0;
      char buffer[1 << 14];
      for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) {
        out.write(buffer, static_cast<std::streamsize>(n));
        total += n;
      }
      if (::pclose(pipe) != 0 || total == 0) throw std::runtime_error("gnuplot failed");
    });
  } catch (const std::exception& e) {
    result.message = "gnuplot failed on " + script.string() + " (" + e.what() + ")";
    return result;
  }
  result.written = true;
  return result;
}

}  // namespace apmap::formats
