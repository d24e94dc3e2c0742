// Comparing AP-localisation methods on data sets with known transmitter positions (issue 8,
// `apmap eval`): every method runs on the same measurements with the default LocateSettings
// (only the method and the thread count change), as a new user would run `apmap locate`, and
// is scored with EvaluateAps (ap_evaluation.h).
//
// Per set and method: the position errors, their median and 90th percentile (Quantile, type 7),
// the 95 % coverage (fraction of truths with an r95 that lie inside it, error ≤ r95), the median
// r95 over those rows (so an honest coverage is seen next to the size of the region that buys
// it) and the wall time of LocateAccessPoints (std::chrono::steady_clock).
//
// A method *wins* a set when its median error ≤ the better (smaller) median of the two
// baselines of issue 8, the strongest reading and the top-10 centroid (IsBaseline). Pooling over
// several sets: pooled median / p90 over all transmitters' errors, pooled coverage (truths
// inside / truths with r95, over all sets), the smallest per-set coverage, the pooled median
// r95, and the number of sets won. Sets marked as simulations are left out of every pooled
// number (a simulation follows the estimator's own model; it is reported, not pooled).
// No I/O: the files are read by apmap::formats and written by formats/eval_report.h.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/locate/ap_evaluation.h"
#include "apmap/locate/ap_locator.h"

namespace apmap::locate {

// One data set: measurements of all its transmitters (and possibly others: every BSSID is
// located, as `apmap locate` would) and the known positions that are scored.
struct ComparisonSet {
  std::string name;
  bool simulation = false;  // reported, never pooled
  std::vector<Measurement> measurements;
  std::vector<KnownAp> truth;
};

struct MethodScore {
  Method method = kDefaultMethod;
  ApEvaluation evaluation;         // per-truth rows, median_m, p90_m, inside95_fraction, ...
  double median_r95_m = kNoValue;  // over rows with an r95; NaN when the method gives none
  double time_s = 0.0;             // wall time of LocateAccessPoints, s
};

struct SetScores {
  std::string name;
  bool simulation = false;
  std::size_t transmitters = 0;     // truths scored
  std::vector<MethodScore> scores;  // in the order the methods were given
};

// The methods as given, duplicates dropped, with the two baselines appended when missing
// (every comparison needs them to say who won).
std::vector<Method> WithBaselines(std::span<const Method> methods);

// Runs every method on set.measurements with LocateSettings{} except .method and .threads
// (threads as LocateSettings::threads: 0 = all cores, must be ≥ 0). Throws what
// LocateAccessPoints throws (std::invalid_argument for threads < 0).
SetScores CompareMethods(const ComparisonSet& set, std::span<const Method> methods,
                         int threads = 0);

// Median of the finite r95 of the rows that have one; NaN when none has.
double MedianR95(const ApEvaluation& evaluation);

// The smaller median error of the baselines in the set; NaN when no baseline was scored or
// none has a median (no estimates).
double BetterBaselineMedian(const SetScores& set);

// Whether method's median ≤ BetterBaselineMedian(set). nullopt for a baseline itself, for a
// method not in the set, and when the better baseline median is NaN; false when the method
// has no median (no estimates) but a baseline has.
std::optional<bool> WinsSet(const SetScores& set, Method method);

struct PooledScore {
  Method method = kDefaultMethod;
  std::size_t sets = 0;          // sets (not simulations) where the method was scored
  std::size_t transmitters = 0;  // truths scored over those sets
  std::size_t estimated = 0;     // of them with an estimate (the pooled errors)
  double median_m = kNoValue, p90_m = kNoValue;
  std::size_t with_r95 = 0, inside95 = 0;
  double coverage = kNoValue;          // inside95 / with_r95
  double min_set_coverage = kNoValue;  // smallest inside95_fraction of a set with r95 rows
  double median_r95_m = kNoValue;      // over all pooled rows with an r95
  std::size_t sets_won = 0;            // WinsSet true
  std::size_t sets_compared = 0;       // WinsSet has a value (0 for the baselines)
};

// One entry per method, in order of first appearance over the sets; simulations skipped.
std::vector<PooledScore> PoolSets(std::span<const SetScores> sets);

}  // namespace apmap::locate
