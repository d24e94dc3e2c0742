// report.md and the CDF plots of `apmap eval` (formats/eval_report.h) from hand-made scores.
#include "apmap/formats/eval_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace apmap::formats {
namespace {

using locate::Method;

Method Candidate() {
  for (Method m : locate::AllMethods()) {
    if (!locate::IsBaseline(m)) return m;
  }
  return Method::kStrongest;
}

// Truth k at (0, 10 k), estimated errors[k] m east of it with r95 = r95[k] (NaN: none).
locate::MethodScore Score(Method method, const std::vector<double>& errors,
                          const std::vector<double>& r95 = {}) {
  std::vector<locate::KnownAp> truth;
  std::vector<locate::EstimatedAp> estimates;
  for (std::size_t k = 0; k < errors.size(); ++k) {
    const std::string bssid = "02:00:00:00:00:0" + std::to_string(k);
    const double y = 10.0 * static_cast<double>(k);
    truth.push_back({bssid, 0.0, y});
    if (std::isfinite(errors[k]))
      estimates.push_back(
          {bssid, errors[k], y, kNoValue, kNoValue, k < r95.size() ? r95[k] : kNoValue});
  }
  locate::MethodScore s;
  s.method = method;
  s.evaluation = locate::EvaluateAps(estimates, truth);
  s.median_r95_m = locate::MedianR95(s.evaluation);
  s.time_s = 0.25;
  return s;
}

std::vector<locate::SetScores> Sets() {
  const Method c = Candidate();
  std::vector<locate::SetScores> sets(3);
  sets[0].name = "a";
  sets[0].transmitters = 3;
  sets[0].scores = {Score(c, {1, 2, 9}, {1.5, 1.0, 10.0}), Score(Method::kStrongest, {2, 4, 6}),
                    Score(Method::kTopCentroid, {1, 3, 5})};
  sets[1].name = "b/c d";
  sets[1].transmitters = 2;
  sets[1].scores = {Score(c, {3, kNoValue}, {4.0}), Score(Method::kStrongest, {1, 1}),
                    Score(Method::kTopCentroid, {2, 2})};
  sets[2].name = "sim";
  sets[2].simulation = true;
  sets[2].transmitters = 1;
  sets[2].scores = {Score(c, {100}, {0.1}), Score(Method::kStrongest, {1}),
                    Score(Method::kTopCentroid, {1})};
  return sets;
}

TEST(EvalReport, OneRowPerSetAndMethodThenThePooledRealSets) {
  const std::vector<std::string> notes{"skipped x: y absent"};
  const std::string md = EvalReportMarkdown(Sets(), notes);
  const std::string c(locate::MethodName(Candidate()));
  const std::string strongest(locate::MethodName(Method::kStrongest));
  // set a: c wins (2 ≤ min(4, 3)), 2 of 3 inside, median r95 1.5.
  EXPECT_NE(md.find("| a | " + c + " | 3 | 2.00 | 7.60 | yes | 67 % (2/3) | 1.50 | 0.25 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| a | " + strongest + " | 3 | 4.00 | 5.60 | – | – | – | 0.25 |"),
            std::string::npos)
      << md;
  // set b: one transmitter without an estimate; median 3 > 1: lost.
  EXPECT_NE(md.find("| b/c d | " + c + " | 1/2 | 3.00 | 3.00 | no | 100 % (1/1) | 4.00 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| sim (simulation) | " + c + " |"), std::string::npos) << md;
  // Pooled over a and b only: errors {1, 2, 3, 9} → median 2.5; 3 of 4 inside; won 1 of 2;
  // smallest per-set coverage 67 %; r95 {1, 1.5, 4, 10} → 2.75.
  EXPECT_NE(md.find("## Pooled over the 2 real sets (5 transmitters)"), std::string::npos) << md;
  EXPECT_NE(md.find("| " + c + " | 2.50 | 7.20 | 1 of 2 | 75 % (3/4) | 67 % | 2.75 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| " + strongest + " | 2.00 | 5.20 | – | – | – | – |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("- skipped x: y absent"), std::string::npos) << md;
}

TEST(EvalReport, PlotFileNamesAreSafe) {
  EXPECT_EQ(EvalPlotFileName("uji-ble-lib"), "cdf-uji-ble-lib.png");
  EXPECT_EQ(EvalPlotFileName("wifi/a b"), "cdf-wifi-a-b.png");
}

TEST(EvalReport, WritesReportAndOnePlotPerSetWithoutTemporaryFiles) {
  const auto dir = std::filesystem::temp_directory_path() / "apmap_eval_report_test";
  std::filesystem::remove_all(dir);
  const std::vector<locate::SetScores> sets = Sets();
  const EvalReportFiles files = WriteEvalReport(dir / "out", sets);
  EXPECT_EQ(files.report, dir / "out" / "report.md");
  std::ifstream in(files.report);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), EvalReportMarkdown(sets));
  EXPECT_EQ(files.plots.size() + files.warnings.size(), sets.size());
  for (const auto& entry : std::filesystem::directory_iterator(dir / "out")) {
    const std::string name = entry.path().filename().string();
    EXPECT_NE(name.rfind(".tmp-", 0), 0u) << name;
  }
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "gnuplot absent";
  }
  ASSERT_EQ(files.plots.size(), sets.size());
  EXPECT_EQ(files.plots[1], dir / "out" / "cdf-b-c-d.png");
  for (const auto& p : files.plots) EXPECT_GT(std::filesystem::file_size(p), 1000u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace apmap::formats
