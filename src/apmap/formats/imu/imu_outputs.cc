#include "apmap/formats/imu/imu_outputs.h"

#include <fmt/format.h>

#include <stdexcept>

#include "apmap/formats/text/file_io.h"

namespace apmap::formats {
namespace {

std::string Terminal(const std::filesystem::path& image, bool enhanced) {
  const std::string mode = enhanced ? " enhanced" : " noenhanced";
  return image.extension() == ".svg" ? "svg size 900,650 dynamic" + mode
                                     : "pngcairo size 900,650" + mode;
}

std::string Quoted(const std::filesystem::path& p) {
  std::string s = p.string();
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "''";
    else
      out += c;
  }
  return out + "'";
}

}  // namespace

void WriteAllanCsv(std::ostream& out, const std::vector<LabelledAllanCurve>& curves) {
  out << "axis,statistic,tau_s,m,deviation,terms,simple_lo,simple_hi,edf,edf_lo,edf_hi\n";
  for (const auto& c : curves) {
    for (const auto& p : c.curve.points) {
      out << fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", c.axis,
                         imu::ToString(c.curve.statistic), p.tau_s, p.m, p.deviation, p.terms,
                         p.simple_lo, p.simple_hi, p.edf, p.edf_lo, p.edf_hi);
    }
  }
}

void WriteAllanCsv(const std::filesystem::path& path,
                   const std::vector<LabelledAllanCurve>& curves) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteAllanCsv(out, curves); });
}

void WriteDriftCsv(std::ostream& out, const std::vector<LabelledDriftCurve>& curves) {
  if (curves.empty()) return;
  out << "t_s";
  for (const auto& c : curves) out << ',' << c.label << "_mean_m," << c.label << "_rms_m";
  out << '\n';
  const auto& t = curves.front().curve.t_s;
  for (const auto& c : curves) {
    if (c.curve.t_s.size() != t.size()) throw std::invalid_argument("drift curves differ in time");
  }
  for (std::size_t k = 0; k < t.size(); ++k) {
    out << fmt::format("{}", t[k]);
    for (const auto& c : curves) {
      out << fmt::format(",{},{}", c.curve.mean_drift_m[k], c.curve.rms_drift_m[k]);
    }
    out << '\n';
  }
}

void WriteDriftCsv(const std::filesystem::path& path,
                   const std::vector<LabelledDriftCurve>& curves) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteDriftCsv(out, curves); });
}

void WriteAllanGnuplotScript(const std::filesystem::path& script_path,
                             const std::filesystem::path& csv_path,
                             const std::filesystem::path& image_path,
                             const std::vector<LabelledAllanCurve>& curves,
                             const std::string& unit_label) {
  WriteFileAtomically(script_path, [&](std::ostream& out) {
    out << "# gnuplot script written by apmap allan; run: gnuplot "
        << script_path.filename().string() << "\n";
    out << "set terminal " << Terminal(image_path, true) << "\nset output " << Quoted(image_path)
        << "\n";
    out << "set datafile separator ','\nset logscale xy\nset grid xtics ytics mxtics mytics\n";
    out << "set format x '10^{%L}'\nset format y '10^{%L}'\nset key bottom left\n";
    out << "set xlabel 'averaging time {/Symbol t} (s)'\n";
    std::string stat =
        curves.empty() ? "adev" : std::string(imu::ToString(curves[0].curve.statistic));
    out << "set ylabel '" << stat << " (" << unit_label << ")'\n";
    out << "set title 'Allan deviation with fitted asymptotes (slope -1/2: white noise N, +1/2: "
           "rate random walk K)'\n";
    std::vector<std::string> plots;
    const char* colors[] = {"#d62728", "#2ca02c", "#1f77b4"};
    for (std::size_t i = 0; i < curves.size(); ++i) {
      const auto& c = curves[i];
      const std::string color = colors[i % 3];
      plots.push_back(
          fmt::format("{} using (strcol(1) eq '{}' ? $3 : NaN):5 with linespoints lw 2 pt 7 "
                      "ps 0.6 lc rgb '{}' title '{} axis'",
                      Quoted(csv_path), c.axis, color, c.axis));
      if (c.readout.random_walk.usable) {
        plots.push_back(
            fmt::format("{:.10g}/sqrt(x) with lines dt 2 lc rgb '{}' title '{} N = "
                        "{:.3g} (fit tau {:.3g}-{:.3g} s)'",
                        c.readout.random_walk.value, color, c.axis, c.readout.random_walk.value,
                        c.readout.random_walk.tau_lo_s, c.readout.random_walk.tau_hi_s));
      }
      if (c.readout.rate_random_walk.usable) {
        plots.push_back(fmt::format(
            "{:.10g}*sqrt(x/3) with lines dt 3 lc rgb '{}' title '{} K = "
            "{:.3g} (fit tau {:.3g}-{:.3g} s)'",
            c.readout.rate_random_walk.value, color, c.axis, c.readout.rate_random_walk.value,
            c.readout.rate_random_walk.tau_lo_s, c.readout.rate_random_walk.tau_hi_s));
      }
      out << fmt::format("set label {} at {:.10g},{:.10g} point pt 6 ps 2 lc rgb '{}'\n", i + 1,
                         c.readout.tau_at_min_s, c.readout.min_deviation, color);
    }
    out << "plot ";
    for (std::size_t i = 0; i < plots.size(); ++i) out << (i ? ", \\\n     " : "") << plots[i];
    out << "\n";
  });
}

void WriteDriftGnuplotScript(const std::filesystem::path& script_path,
                             const std::filesystem::path& csv_path,
                             const std::filesystem::path& image_path,
                             const std::vector<LabelledDriftCurve>& curves) {
  WriteFileAtomically(script_path, [&](std::ostream& out) {
    out << "# gnuplot script written by apmap simulate ins\n";
    out << "set terminal " << Terminal(image_path, false) << "\nset output " << Quoted(image_path)
        << "\n";
    out << "set datafile separator ','\nset key top left\nset grid\n";
    out << "set xlabel 'time (s)'\nset ylabel 'mean position drift (m)'\n";
    out << "set title 'Strapdown INS drift, mean over Monte Carlo runs (thesis Fig. 4.1)'\n";
    out << "plot ";
    for (std::size_t i = 0; i < curves.size(); ++i) {
      out << (i ? ", \\\n     " : "")
          << fmt::format("{} every ::1 using 1:{} with lines lw 2 dt {} title '{}'",
                         Quoted(csv_path), 2 + 2 * i, i + 1, curves[i].label);
    }
    out << "\n";
  });
}

}  // namespace apmap::formats
