#include "apmap/nav/step_detector.h"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "step_signal.h"

namespace apmap::nav {
namespace {

using apmap::testing::SimulateTable;
using apmap::testing::SimulateWalk;
using apmap::testing::WalkSpec;

std::vector<StepEvent> Detect(StepDetector& detector, const std::vector<Vec3Sample>& samples) {
  std::vector<StepEvent> events;
  for (const Vec3Sample& s : samples) {
    const int n = detector.Update(s.t_s, s.value);
    for (int k = 0; k < n; ++k) events.push_back(detector.NewStep(k));
  }
  return events;
}

std::vector<StepEvent> Detect(const StepDetectorSettings& settings,
                              const std::vector<Vec3Sample>& samples) {
  StepDetector detector(settings);
  std::vector<StepEvent> events = Detect(detector, samples);
  EXPECT_EQ(detector.step_count(), static_cast<std::int64_t>(events.size()));
  return events;
}

TEST(StepDetector, SyntheticWalkGivesTheKnownCountWithDefaultsAndThesisSettings) {
  // Several seeds and cadences from a slow walk to the thesis' 2 steps/s.
  for (double cadence_hz : {1.3, 1.8, 2.1}) {
    for (unsigned seed : {1u, 2u, 3u}) {
      WalkSpec spec;
      spec.steps = 120;
      spec.cadence_hz = cadence_hz;
      spec.seed = seed;
      const std::vector<Vec3Sample> walk = SimulateWalk(spec);
      EXPECT_EQ(Detect(StepDetectorSettings{}, walk).size(), 120u)
          << "defaults, cadence " << cadence_hz << " seed " << seed;
      EXPECT_EQ(Detect(StepDetectorSettings::Thesis(), walk).size(), 120u)
          << "thesis, cadence " << cadence_hz << " seed " << seed;
    }
  }
}

TEST(StepDetector, StepTimesFallWithinTheirStepAndCarryTheExtrema) {
  WalkSpec spec;
  spec.steps = 40;
  spec.period_jitter = 0.0;
  spec.amplitude_jitter = 0.0;
  spec.right_left_ratio = 1.0;
  const std::vector<StepEvent> events = Detect(StepDetectorSettings{}, SimulateWalk(spec));
  ASSERT_EQ(events.size(), 40u);
  const double period_s = 1.0 / spec.cadence_hz;
  for (std::size_t k = 0; k < events.size(); ++k) {
    // Step k occupies [5 + k P, 5 + (k + 1) P]; the detector fires on the rising flank of the
    // filtered magnitude, delayed by the filter (group delay ≈ 0.2 s at 2 Hz / 20 Hz).
    const double start_s = spec.still_before_s + static_cast<double>(k) * period_s;
    EXPECT_GT(events[k].t_s, start_s) << k;
    EXPECT_LT(events[k].t_s, start_s + period_s + 0.3) << k;
    if (k > 0) {
      EXPECT_NEAR(events[k].t_s - events[k - 1].t_s, period_s, 0.06) << k;
      EXPECT_EQ(events[k].index, static_cast<std::int64_t>(std::llround(events[k].t_s * 20.0)));
      // y swings by roughly ±A |H(1.8 Hz)| around gravity.
      EXPECT_GT(events[k].magnitude_max_mps2, kStandardGravity + 1.0) << k;
      EXPECT_LT(events[k].magnitude_min_mps2, kStandardGravity - 1.0) << k;
      EXPECT_LT(events[k].magnitude_max_mps2, kStandardGravity + 3.0) << k;
    }
  }
}

TEST(StepDetector, WalkingGateReportsTheGatedStepsRetroactively) {
  WalkSpec spec;
  spec.steps = 30;
  const std::vector<Vec3Sample> walk = SimulateWalk(spec);
  StepDetectorSettings ungated;
  ungated.walking_gate = false;
  const std::vector<StepEvent> reference = Detect(ungated, walk);

  StepDetector detector;  // gate on, 5 steps
  std::vector<StepEvent> events;
  int largest_batch = 0;
  for (const Vec3Sample& s : walk) {
    const int n = detector.Update(s.t_s, s.value);
    largest_batch = std::max(largest_batch, n);
    if (n > 1) {
      EXPECT_EQ(events.size(), 0u) << "only the gate opening releases a batch";
    }
    for (int k = 0; k < n; ++k) events.push_back(detector.NewStep(k));
    if (n > 0) {
      EXPECT_TRUE(detector.walking());
    }
  }
  EXPECT_EQ(largest_batch, detector.settings().gate_steps);
  ASSERT_EQ(events.size(), reference.size());
  for (std::size_t k = 0; k < events.size(); ++k) {
    EXPECT_EQ(events[k].index, reference[k].index);
    EXPECT_DOUBLE_EQ(events[k].t_s, reference[k].t_s);
    EXPECT_DOUBLE_EQ(events[k].magnitude_max_mps2, reference[k].magnitude_max_mps2);
  }
  EXPECT_FALSE(detector.walking());  // 5 s still at the end closed the gate
}

TEST(StepDetector, PhoneOnATableGivesNoSteps) {
  // Quiet table; a table knocked every 2 s (30 ms, 3 m/s²: the low-pass removes it); and the
  // phone nudged every 2 s (a 0.3 s, 4 m/s² bump, as when it is touched or picked up).
  const std::vector<Vec3Sample> quiet = SimulateTable(120.0, 0.03, 0.0, 0.0, 1.0, 5);
  const std::vector<Vec3Sample> knocked = SimulateTable(120.0, 0.03, 3.0, 0.03, 2.0, 6);
  const std::vector<Vec3Sample> nudged = SimulateTable(120.0, 0.03, 4.0, 0.3, 2.0, 7);
  EXPECT_EQ(Detect(StepDetectorSettings{}, quiet).size(), 0u);
  EXPECT_EQ(Detect(StepDetectorSettings{}, knocked).size(), 0u);
  EXPECT_EQ(Detect(StepDetectorSettings{}, nudged).size(), 0u);
  EXPECT_EQ(Detect(StepDetectorSettings::Thesis(), quiet).size(), 0u);
  EXPECT_EQ(Detect(StepDetectorSettings::Thesis(), knocked).size(), 0u);
  // Without the walking gate every nudge is a step (60 nudges in 120 s).
  EXPECT_GE(Detect(StepDetectorSettings::Thesis(), nudged).size(), 55u);
  StepDetectorSettings no_gate;
  no_gate.walking_gate = false;
  EXPECT_GE(Detect(no_gate, nudged).size(), 55u);
}

TEST(StepDetector, StartOfLogHasNoTransientFromGravity) {
  // The log starts while standing still: the steady-state filter start gives no step even
  // with a low threshold and no gate; a zero-state filter would see a 9.8 m/s² jump.
  StepDetectorSettings s = StepDetectorSettings::Thesis();
  s.threshold_mps3 = 0.5;
  EXPECT_EQ(Detect(s, SimulateTable(10.0, 0.01, 0.0, 0.0, 1.0, 9)).size(), 0u);
}

TEST(StepDetector, DuplicatesLateAndNonFiniteSamplesDoNotChangeTheCount) {
  WalkSpec spec;
  spec.steps = 60;
  std::vector<Vec3Sample> walk = SimulateWalk(spec);
  const std::size_t expected = Detect(StepDetectorSettings{}, walk).size();
  std::vector<Vec3Sample> dirty;
  for (std::size_t i = 0; i < walk.size(); ++i) {
    dirty.push_back(walk[i]);
    if (i % 7 == 0) dirty.push_back(walk[i]);                // duplicate
    if (i % 11 == 0 && i > 0) dirty.push_back(walk[i - 1]);  // late
    if (i % 13 == 0) {
      Vec3Sample bad = walk[i];
      bad.t_s += 1e-4;
      bad.value.x() = std::numeric_limits<double>::quiet_NaN();
      dirty.push_back(bad);
    }
  }
  StepDetector detector;
  EXPECT_EQ(Detect(detector, dirty).size(), expected);
  EXPECT_GT(detector.dropped_sample_count(), 0);
}

TEST(StepDetector, GapRestartsWithoutSpuriousSteps) {
  // A 3 s hole in the middle of a walk (the app paused): no interpolation across it, the
  // filter restarts in steady state; the steps inside the hole are lost, no extra ones appear.
  WalkSpec spec;
  spec.steps = 80;
  spec.period_jitter = 0.0;
  const std::vector<Vec3Sample> walk = SimulateWalk(spec);
  std::vector<Vec3Sample> holed;
  for (const Vec3Sample& s : walk) {
    if (s.t_s < 20.0 || s.t_s > 23.0) holed.push_back(s);
  }
  StepDetector detector;
  const std::size_t count = Detect(detector, holed).size();
  EXPECT_EQ(detector.gap_count(), 1);
  const double lost = 3.0 * spec.cadence_hz;  // ≈ 5.4 steps inside the hole
  EXPECT_LE(count, 80u - static_cast<std::size_t>(lost));
  EXPECT_GE(count, 80u - static_cast<std::size_t>(lost) - 2u);
}

TEST(StepDetector, ResetReproducesTheSameResult) {
  WalkSpec spec;
  spec.steps = 25;
  const std::vector<Vec3Sample> walk = SimulateWalk(spec);
  StepDetector detector;
  const std::vector<StepEvent> first = Detect(detector, walk);
  detector.Reset();
  EXPECT_EQ(detector.step_count(), 0);
  const std::vector<StepEvent> second = Detect(detector, walk);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t k = 0; k < first.size(); ++k) EXPECT_EQ(first[k].index, second[k].index);
}

TEST(StepDetector, RefractoryPeriodCapsTheCadence) {
  // 3 steps/s with a 0.5 s refractory period: at most one step per 0.5 s is counted.
  WalkSpec spec;
  spec.steps = 60;
  spec.cadence_hz = 3.0;
  spec.amplitude_mps2 = 6.0;
  StepDetectorSettings s;
  s.cutoff_hz = 4.0;
  s.min_step_interval_s = 0.5;
  const std::vector<StepEvent> events = Detect(s, SimulateWalk(spec));
  ASSERT_GT(events.size(), 10u);
  EXPECT_LT(events.size(), 60u);
  for (std::size_t k = 1; k < events.size(); ++k) {
    EXPECT_GE(events[k].t_s - events[k - 1].t_s, 0.5 - 1e-9);
  }
}

TEST(StepDetector, RejectsBadSettings) {
  auto with = [](auto change) {
    StepDetectorSettings s;
    change(s);
    return s;
  };
  using S = StepDetectorSettings;
  EXPECT_THROW(StepDetector(with([](S& s) { s.rate_hz = 2.0; })), std::invalid_argument);
  EXPECT_THROW(StepDetector(with([](S& s) { s.cutoff_hz = 10.0; })), std::invalid_argument);
  EXPECT_THROW(StepDetector(with([](S& s) { s.filter_order = 9; })), std::invalid_argument);
  EXPECT_THROW(StepDetector(with([](S& s) { s.threshold_mps3 = 0.0; })), std::invalid_argument);
  EXPECT_THROW(StepDetector(with([](S& s) { s.threshold_mps3 = std::nan(""); })),
               std::invalid_argument);
  EXPECT_THROW(StepDetector(with([](S& s) { s.adaptive_threshold_fraction = 1.0; })),
               std::invalid_argument);
  EXPECT_THROW(StepDetector(with([](S& s) { s.adaptive_window_s = 0.0; })), std::invalid_argument);
  EXPECT_THROW(StepDetector(with([](S& s) { s.min_step_interval_s = 2.0; })),
               std::invalid_argument);
  EXPECT_THROW(StepDetector(with([](S& s) { s.gate_steps = 1; })), std::invalid_argument);
  EXPECT_THROW(StepDetector(with([](S& s) { s.max_step_interval_s = 0.0; })),
               std::invalid_argument);
  EXPECT_THROW(StepDetector(with([](S& s) { s.max_gap_s = 0.01; })), std::invalid_argument);
  EXPECT_NO_THROW(StepDetector{StepDetectorSettings::Thesis()});
  EXPECT_NO_THROW(StepDetector());
}

TEST(StepDetector, ThesisSettingsAreThePublishedPipeline) {
  const StepDetectorSettings s = StepDetectorSettings::Thesis();
  EXPECT_EQ(s.rate_hz, 20.0);
  EXPECT_EQ(s.filter_order, 4);
  EXPECT_EQ(s.cutoff_hz, 2.0);
  EXPECT_EQ(s.adaptive_threshold_fraction, 0.0);
  EXPECT_FALSE(s.hysteresis);
  EXPECT_EQ(s.min_step_interval_s, 0.0);
  EXPECT_FALSE(s.walking_gate);
}

}  // namespace
}  // namespace apmap::nav
