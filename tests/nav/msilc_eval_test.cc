// Dead reckoning on the 18 MS ILC site 2 F4 walks (../shared/data/msilc-site2-f4, skipped
// when absent): start position and heading from the first two waypoints (thesis §8.2), the
// position error at every waypoint (trajectory interpolated in time), median and p90 over all
// waypoints, for the thesis design and for apmap's defaults, and a 1-D search of the best
// single constant step length. Numbers recorded in docs/accuracy.md
// "## Dead reckoning (MS ILC site 2 F4)"; the asserted bounds are the recorded values plus a
// small margin, so a regression fails here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "apmap/core/statistics.h"
#include "apmap/formats/logs/log_reader.h"
#include "apmap/nav/replay.h"
#include "apmap/nav/trajectory_evaluation.h"
#include "test_data.h"

namespace apmap::nav {
namespace {

constexpr const char* kWalkDir = "msilc-site2-f4/path_data_files";

std::vector<formats::SensorLog> LoadWalks() {
  std::vector<std::filesystem::path> paths;
  for (const auto& entry :
       std::filesystem::directory_iterator(::apmap::testing::SharedDataPath(kWalkDir))) {
    if (entry.path().extension() == ".txt") paths.push_back(entry.path());
  }
  std::sort(paths.begin(), paths.end());
  std::vector<formats::SensorLog> logs;
  for (const auto& p : paths) logs.push_back(formats::ReadSensorLog(p));
  return logs;
}

struct Pooled {
  std::vector<PositionErrorSample> samples;
  double median_m = 0.0;
  double p90_m = 0.0;
  double mean_m = 0.0;
  double ate_m = 0.0;  // pooled RMS
  double rte_mean_m = 0.0;
};

Pooled Evaluate(const std::vector<formats::SensorLog>& logs, NavigatorSettings settings) {
  Pooled out;
  std::vector<double> errors;
  double sum_sq = 0.0;
  double rte_sum = 0.0;
  for (const formats::SensorLog& log : logs) {
    const StartPose start = StartPoseFromTruth(log.truth);
    settings.tracker.start_position_m = start.position_m;
    settings.tracker.start_heading_rad = start.heading_rad;
    const ReplayResult r = ReplayNavigator(settings, log.accel, log.gyro, log.mag);
    std::vector<TimedPosition> truth;
    for (const TruthPoint& p : log.truth) truth.push_back({p.t_s, p.x_m, p.y_m});
    const TrackEvaluation ev = EvaluateTrack(r.trajectory, truth);
    rte_sum += ev.rte_m;
    for (const PositionErrorSample& s : ev.errors) {
      out.samples.push_back(s);
      errors.push_back(s.error_m);
      sum_sq += s.error_m * s.error_m;
      out.mean_m += s.error_m;
    }
  }
  out.median_m = Quantile(errors, 0.5);
  out.p90_m = Quantile(errors, 0.9);
  out.mean_m /= static_cast<double>(errors.size());
  out.ate_m = std::sqrt(sum_sq / static_cast<double>(errors.size()));
  out.rte_mean_m = rte_sum / static_cast<double>(logs.size());
  return out;
}

void Print(const char* label, const Pooled& p) {
  std::printf(
      "%-34s waypoints=%zu median=%.2f m p90=%.2f m mean=%.2f m ATE=%.2f m RTE(mean)=%.2f m\n",
      label, p.samples.size(), p.median_m, p.p90_m, p.mean_m, p.ate_m, p.rte_mean_m);
}

class MsIlcEval : public ::testing::Test {
 protected:
  void SetUp() override {
    APMAP_REQUIRE_SHARED_DATA(kWalkDir);
    static const std::vector<formats::SensorLog> logs = LoadWalks();
    logs_ = &logs;
  }
  const std::vector<formats::SensorLog>* logs_ = nullptr;
};

TEST_F(MsIlcEval, ThesisDesignAndDefaults) {
  ASSERT_EQ(logs_->size(), 18u);
  const Pooled thesis = Evaluate(*logs_, NavigatorSettings::Thesis());
  const Pooled ours = Evaluate(*logs_, NavigatorSettings{});
  Print("thesis design (0.9 m)", thesis);
  Print("apmap defaults", ours);
  EXPECT_EQ(thesis.samples.size(), 131u);
  // Recorded: thesis 5.82 / 17.41 m; defaults 3.66 / 11.26 m (docs/accuracy.md).
  EXPECT_LT(thesis.median_m, 5.82 + 0.1);
  EXPECT_LT(thesis.p90_m, 17.41 + 0.3);
  EXPECT_LT(ours.median_m, 3.66 + 0.1);
  EXPECT_LT(ours.p90_m, 11.26 + 0.3);
  EXPECT_LT(ours.median_m, thesis.median_m);
  EXPECT_LT(ours.p90_m, thesis.p90_m);

  // The error model of §8.4 refitted on these waypoints (reported, not asserted beyond
  // being usable with a positive distance coefficient).
  const ErrorModelFit fit = FitErrorModel(ours.samples);
  ASSERT_TRUE(fit.summary.usable);
  std::printf("error model fit (defaults): c=%.4f k1=%.4f k2=%.4f residual_std=%.2f m\n",
              fit.model.c_m, fit.model.k1_mps, fit.model.k2, fit.summary.residual_std);
  EXPECT_GT(fit.model.k2, 0.0);
}

TEST_F(MsIlcEval, Ablation) {
  // From the thesis design to the defaults, one mechanism at a time (docs/accuracy.md).
  NavigatorSettings s = NavigatorSettings::Thesis();
  s.tracker.step_length.constant_m = 0.7;
  const Pooled short_steps = Evaluate(*logs_, s);
  Print("thesis + 0.7 m steps", short_steps);
  s.tracker.step_heading = StepHeading::kStepMean;
  s.step_detector = StepDetectorSettings{};
  const Pooled mean_heading = Evaluate(*logs_, s);
  Print("+ step-mean heading, default det.", mean_heading);
  s.tracker.orientation.heading_mode = HeadingMode::kVerticalRate;
  const Pooled vertical = Evaluate(*logs_, s);
  Print("+ vertical-rate heading", vertical);
  NavigatorSettings no_tilt;
  no_tilt.tracker.orientation.tilt_correction_gain_per_s = 0.0;
  const Pooled without_tilt = Evaluate(*logs_, no_tilt);
  Print("defaults without tilt correction", without_tilt);
  NavigatorSettings weinberg;
  weinberg.tracker.step_length.model = StepLengthSettings::Model::kWeinberg;
  const Pooled weinberg_result = Evaluate(*logs_, weinberg);
  Print("defaults with Weinberg K=0.45", weinberg_result);
  // Recorded: 4.06/12.39, 3.75/12.78, 3.66/11.25, 3.66/11.23, 3.01/12.63 (median/p90, m).
  EXPECT_LT(vertical.p90_m, mean_heading.p90_m - 1.0);  // vertical rate: the p90 gain
  EXPECT_NEAR(without_tilt.median_m, 3.66, 0.1);        // tilt correction neutral here
  EXPECT_LT(weinberg_result.median_m, 3.01 + 0.1);
  EXPECT_LT(weinberg_result.p90_m, 12.63 + 0.3);
}

TEST_F(MsIlcEval, BestSingleStepLength) {
  // 1-D search of one constant step length for all walks, minimising the mean waypoint
  // error: 0.50…1.00 m by 0.05, then ±0.04 m by 0.01 around the best.
  auto mean_for = [&](double length_m, Pooled* out) {
    NavigatorSettings s;
    s.tracker.step_length.constant_m = length_m;
    *out = Evaluate(*logs_, s);
    return out->mean_m;
  };
  Pooled p;
  double best = 0.5;
  double best_mean = 1e9;
  for (double l = 0.5; l <= 1.0 + 1e-9; l += 0.05) {
    const double m = mean_for(l, &p);
    if (m < best_mean) best_mean = m, best = l;
  }
  const double coarse = best;
  for (double l = coarse - 0.04; l <= coarse + 0.04 + 1e-9; l += 0.01) {
    const double m = mean_for(l, &p);
    if (m < best_mean) best_mean = m, best = l;
  }
  mean_for(best, &p);
  std::printf("best single step length %.2f m: ", best);
  Print("", p);
  // Recorded: 0.69 m (mean 5.32 m, as 0.70 m). The default (0.7 m, chosen from the body-height
  // rule) is within 0.05 m.
  EXPECT_NEAR(best, 0.7, 0.05);
}

}  // namespace
}  // namespace apmap::nav
