#include "apmap/locate/method_comparison.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "apmap/core/statistics.h"

namespace apmap::locate {
namespace {

const MethodScore* FindScore(const SetScores& set, Method method) {
  for (const MethodScore& s : set.scores) {
    if (s.method == method) return &s;
  }
  return nullptr;
}

std::vector<EstimatedAp> Estimates(const LocateSummary& summary) {
  std::vector<EstimatedAp> out;
  out.reserve(summary.aps.size());
  for (const ApResult& r : summary.aps) {
    // A row without a position stays NaN (EvaluateAps counts it missing).
    out.push_back({r.bssid, r.has_position ? r.x_m : kNoValue, r.has_position ? r.y_m : kNoValue,
                   r.a_m2, r.area95_m2, r.r95_m});
  }
  return out;
}

}  // namespace

std::vector<Method> WithBaselines(std::span<const Method> methods) {
  std::vector<Method> out;
  for (Method m : methods) {
    if (std::find(out.begin(), out.end(), m) == out.end()) out.push_back(m);
  }
  for (Method m : AllMethods()) {
    if (IsBaseline(m) && std::find(out.begin(), out.end(), m) == out.end()) out.push_back(m);
  }
  return out;
}

SetScores CompareMethods(const ComparisonSet& set, std::span<const Method> methods, int threads) {
  SetScores out;
  out.name = set.name;
  out.simulation = set.simulation;
  out.transmitters = set.truth.size();
  for (Method m : methods) {
    LocateSettings settings;
    settings.method = m;
    settings.threads = threads;
    const auto start = std::chrono::steady_clock::now();
    const LocateSummary summary = LocateAccessPoints(set.measurements, settings);
    const auto stop = std::chrono::steady_clock::now();
    MethodScore score;
    score.method = m;
    score.time_s = std::chrono::duration<double>(stop - start).count();
    score.evaluation = EvaluateAps(Estimates(summary), set.truth);
    score.median_r95_m = MedianR95(score.evaluation);
    out.scores.push_back(std::move(score));
  }
  return out;
}

double MedianR95(const ApEvaluation& evaluation) {
  std::vector<double> r95;
  for (const ApErrorRow& row : evaluation.rows) {
    if (row.inside95 && std::isfinite(row.r95_m)) r95.push_back(row.r95_m);
  }
  return Quantile(std::move(r95), 0.5);
}

double BetterBaselineMedian(const SetScores& set) {
  double best = kNoValue;
  for (const MethodScore& s : set.scores) {
    if (!IsBaseline(s.method) || !std::isfinite(s.evaluation.median_m)) continue;
    if (!std::isfinite(best) || s.evaluation.median_m < best) best = s.evaluation.median_m;
  }
  return best;
}

std::optional<bool> WinsSet(const SetScores& set, Method method) {
  if (IsBaseline(method)) return std::nullopt;
  const MethodScore* score = FindScore(set, method);
  const double baseline = BetterBaselineMedian(set);
  if (score == nullptr || !std::isfinite(baseline)) return std::nullopt;
  const double median = score->evaluation.median_m;
  return std::isfinite(median) && median <= baseline;
}

std::vector<PooledScore> PoolSets(std::span<const SetScores> sets) {
  std::vector<PooledScore> pooled;
  std::vector<std::vector<double>> errors, r95;
  for (const SetScores& set : sets) {
    if (set.simulation) continue;
    for (const MethodScore& s : set.scores) {
      auto it = std::find_if(pooled.begin(), pooled.end(),
                             [&](const PooledScore& p) { return p.method == s.method; });
      if (it == pooled.end()) {
        pooled.push_back(PooledScore{});
        pooled.back().method = s.method;
        errors.emplace_back();
        r95.emplace_back();
        it = pooled.end() - 1;
      }
      const auto k = static_cast<std::size_t>(it - pooled.begin());
      PooledScore& p = *it;
      const ApEvaluation& ev = s.evaluation;
      ++p.sets;
      p.transmitters += ev.rows.size();
      for (const ApErrorRow& row : ev.rows) {
        if (!row.estimated) continue;
        ++p.estimated;
        errors[k].push_back(row.error_m);
        if (row.inside95) {
          ++p.with_r95;
          if (*row.inside95) ++p.inside95;
          r95[k].push_back(row.r95_m);
        }
      }
      if (ev.with_r95 > 0 && std::isfinite(ev.inside95_fraction)) {
        p.min_set_coverage = std::isfinite(p.min_set_coverage)
                                 ? std::min(p.min_set_coverage, ev.inside95_fraction)
                                 : ev.inside95_fraction;
      }
      const std::optional<bool> won = WinsSet(set, s.method);
      if (won) {
        ++p.sets_compared;
        if (*won) ++p.sets_won;
      }
    }
  }
  for (std::size_t k = 0; k < pooled.size(); ++k) {
    PooledScore& p = pooled[k];
    p.median_m = Quantile(errors[k], 0.5);
    p.p90_m = Quantile(errors[k], 0.9);
    p.median_r95_m = Quantile(r95[k], 0.5);
    if (p.with_r95 > 0)
      p.coverage = static_cast<double>(p.inside95) / static_cast<double>(p.with_r95);
  }
  return pooled;
}

}  // namespace apmap::locate
