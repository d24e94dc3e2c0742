// The report of `apmap eval` (issue 8): report.md and one error-CDF plot per data set.
//
// report.md holds two markdown tables. The first has one row per set × method: set, method,
// APs (truths scored; "k/N" when only k got a position), median and p90 error (m), won (median ≤
// the better baseline's, locate::WinsSet; '–' for the baselines themselves), 95 % coverage
// (truths inside r95 / truths with an r95), median r95 (m) and the wall time of the locate run
// (s). The second pools each method over the real sets only (locate::PoolSets: simulations are
// reported in the first table and left out here): pooled median and p90, groups won "k of N",
// pooled coverage, the smallest per-set coverage and the pooled median r95. Missing values are
// '–'. Free-text notes (sets skipped, and why) follow the tables.
//
// cdf-<set>.png: every method's error CDF on one plot (fraction of the set's truths with an
// error ≤ x, so a method that leaves truths without a position never reaches 1), drawn by
// gnuplot through plot.h; a missing gnuplot gives a warning, not an error.
//
// Files are written under a temporary name in the output folder and renamed, so a reader never
// sees a half-written report; the plots' gnuplot data and script are removed once drawn.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "apmap/locate/method_comparison.h"

namespace apmap::formats {

// The text of report.md (pure). notes: one markdown bullet each, after the tables.
std::string EvalReportMarkdown(std::span<const locate::SetScores> sets,
                               std::span<const std::string> notes = {});

// "cdf-<set>.png", with every character of the set name other than [A-Za-z0-9._-] as '-'.
std::string EvalPlotFileName(const std::string& set_name);

struct EvalReportFiles {
  std::filesystem::path report;              // <dir>/report.md
  std::vector<std::filesystem::path> plots;  // the CDF plots drawn
  std::vector<std::string> warnings;         // plots not drawn (no gnuplot, gnuplot failed)
};

// Creates dir if needed, writes report.md and one CDF plot per set with at least one error.
// Throws std::runtime_error naming the path when a file cannot be written or renamed.
EvalReportFiles WriteEvalReport(const std::filesystem::path& dir,
                                std::span<const locate::SetScores> sets,
                                std::span<const std::string> notes = {});

}  // namespace apmap::formats
