#include "apmap/formats/aps/eval_report.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "apmap/formats/plots/plot.h"
#include "apmap/formats/text/file_io.h"

namespace apmap::formats {
namespace {

constexpr const char* kNone = "–";

std::string Metres(double v) { return std::isfinite(v) ? fmt::format("{:.2f}", v) : kNone; }

std::string Coverage(std::size_t inside, std::size_t total) {
  if (total == 0) return kNone;
  return fmt::format("{:.0f} % ({}/{})",
                     100.0 * static_cast<double>(inside) / static_cast<double>(total), inside,
                     total);
}

std::string Percent(double fraction) {
  return std::isfinite(fraction) ? fmt::format("{:.0f} %", 100.0 * fraction) : kNone;
}

std::string BaselineNames() {
  std::string out;
  for (locate::Method m : locate::AllMethods()) {
    if (!locate::IsBaseline(m)) continue;
    out += fmt::format("{}`{}`", out.empty() ? "" : ", ", locate::MethodName(m));
  }
  return out;
}

std::size_t Inside(const locate::ApEvaluation& ev) {
  std::size_t inside = 0;
  for (const locate::ApErrorRow& row : ev.rows) {
    if (row.inside95 && *row.inside95) ++inside;
  }
  return inside;
}

void Rename(const std::filesystem::path& from, const std::filesystem::path& to) {
  std::error_code ec;
  std::filesystem::rename(from, to, ec);
  if (ec)
    throw std::runtime_error(to.string() + ": cannot rename " + from.string() + ": " +
                             ec.message());
}

void RemoveQuietly(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::remove(path, ec);
}

}  // namespace

std::string EvalPlotFileName(const std::string& set_name) {
  std::string safe = set_name;
  for (char& c : safe) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    if (!ok) c = '-';
  }
  return "cdf-" + safe + ".png";
}

std::string EvalReportMarkdown(std::span<const locate::SetScores> sets,
                               std::span<const std::string> notes) {
  std::string out = "# apmap eval\n\n";
  out += fmt::format(
      "Every method on every data set with the default settings (`apmap locate MEAS --method "
      "M`). Errors in m from the known positions; *won*: median ≤ the better median of the "
      "baselines {}; *95 % coverage*: truths inside their 95 % region (error ≤ r95) / truths "
      "with an r95; *time*: wall time of the locate run, s.\n\n",
      BaselineNames());
  out +=
      "| set | method | APs | median m | p90 m | won | 95 % coverage | median r95 m | time s |\n";
  out += "|---|---|---|---|---|---|---|---|---|\n";
  bool any_simulation = false;
  for (const locate::SetScores& set : sets) {
    any_simulation = any_simulation || set.simulation;
    const std::string set_name = set.simulation ? set.name + " (simulation)" : set.name;
    for (const locate::MethodScore& s : set.scores) {
      const locate::ApEvaluation& ev = s.evaluation;
      const std::string aps = ev.missing > 0 ? fmt::format("{}/{}", ev.estimated, ev.rows.size())
                                             : fmt::format("{}", ev.rows.size());
      const std::optional<bool> won = locate::WinsSet(set, s.method);
      out += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {:.2f} |\n", set_name,
                         locate::MethodName(s.method), aps, Metres(ev.median_m), Metres(ev.p90_m),
                         won ? (*won ? "yes" : "no") : kNone, Coverage(Inside(ev), ev.with_r95),
                         Metres(s.median_r95_m), s.time_s);
    }
  }
  if (any_simulation) {
    out += "\nSimulations are reported here and left out of the pooled table.\n";
  }

  const std::vector<locate::PooledScore> pooled = locate::PoolSets(sets);
  std::size_t real_sets = 0, real_transmitters = 0;
  for (const locate::SetScores& set : sets) {
    if (set.simulation) continue;
    ++real_sets;
    real_transmitters += set.transmitters;
  }
  out += fmt::format("\n## Pooled over the {} real set{} ({} transmitters)\n\n", real_sets,
                     real_sets == 1 ? "" : "s", real_transmitters);
  if (pooled.empty()) {
    out += "No real set was evaluated.\n";
  } else {
    out +=
        "| method | pooled median m | pooled p90 m | groups won | pooled 95 % coverage | min "
        "per-set coverage | median r95 m |\n";
    out += "|---|---|---|---|---|---|---|\n";
    for (const locate::PooledScore& p : pooled) {
      const std::string won = locate::IsBaseline(p.method) || p.sets_compared == 0
                                  ? std::string(kNone)
                                  : fmt::format("{} of {}", p.sets_won, p.sets_compared);
      out += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", locate::MethodName(p.method),
                         Metres(p.median_m), Metres(p.p90_m), won, Coverage(p.inside95, p.with_r95),
                         Percent(p.min_set_coverage), Metres(p.median_r95_m));
    }
  }
  if (!notes.empty()) {
    out += "\n";
    for (const std::string& note : notes) out += "- " + note + "\n";
  }
  return out;
}

EvalReportFiles WriteEvalReport(const std::filesystem::path& dir,
                                std::span<const locate::SetScores> sets,
                                std::span<const std::string> notes) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create: " + ec.message());
  EvalReportFiles files;

  for (const locate::SetScores& set : sets) {
    PlotSpec spec;
    spec.title = fmt::format("{}: AP position error CDF ({} transmitters{})", set.name,
                             set.transmitters, set.simulation ? ", simulation" : "");
    spec.x_label = "error (m)";
    spec.y_label = "fraction of transmitters";
    for (const locate::MethodScore& s : set.scores) {
      const std::vector<double>& e = s.evaluation.sorted_errors_m;
      if (e.empty() || set.transmitters == 0) continue;
      PlotSeries series;
      series.title = std::string(locate::MethodName(s.method));
      series.style = "steps";
      const auto n = static_cast<double>(set.transmitters);
      series.x.push_back(0.0);
      series.y.push_back(0.0);
      for (std::size_t k = 0; k < e.size(); ++k) {
        series.x.push_back(e[k]);
        series.y.push_back(static_cast<double>(k + 1) / n);
      }
      spec.series.push_back(std::move(series));
    }
    if (spec.series.empty()) continue;
    const std::string name = EvalPlotFileName(set.name);
    const std::filesystem::path final_path = dir / name;
    const std::filesystem::path temp_path = dir / (".tmp-" + name);
    const PlotResult result = WritePlot(spec, temp_path);
    RemoveQuietly(temp_path.string() + ".dat");
    RemoveQuietly(temp_path.string() + ".gp");
    if (result.written) {
      Rename(temp_path, final_path);
      files.plots.push_back(final_path);
    } else {
      RemoveQuietly(temp_path);
      files.warnings.push_back(
          fmt::format("{} not drawn: gnuplot missing or failed (apt-get install gnuplot-nox)",
                      final_path.string()));
    }
  }

  files.report = dir / "report.md";
  WriteFileAtomically(files.report,
                      [&](std::ostream& out) { out << EvalReportMarkdown(sets, notes); });
  return files;
}

}  // namespace apmap::formats
