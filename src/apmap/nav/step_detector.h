// Step detection from the accelerometer (thesis §6).
//
//   m(t)  = |a(t)|                              magnitude of specific force, m/s²
//   y(i)  = LowPass(Resample(m, f_s))(i)       f_s = 20 Hz, 4th-order Butterworth, f_c = 2 Hz
//   y'(i) = (y(i) − y(i−1)) / (t(i) − t(i−1))  (m/s²)/s = m/s³
//   step at i  ⇔  y'(i−1) − T > 0  and  y'(i) − T < 0          (§6.4)
//
// y' crosses T from above once per step, on the rising flank of y shortly before its maximum.
// Resampling: core/resampler.h (duplicates and late samples dropped, gaps > max_gap_s restart
// the grid and the filter in steady state). Filter: core/butterworth.h, initialised in steady
// state at the first |a| so that gravity does not produce a start transient.
//
// Options beyond the thesis (all off in StepDetectorSettings::Thesis(); on by default), each
// documented on its field below:
//  - adaptive threshold: T(i) = max(threshold_mps3, f · √2 · RMS_W(y')), i.e. a fraction f of the
//    peak slope of a sinusoid with the recent RMS slope, so strong walking (bag, pocket) ignores
//    the small secondary slope bumps that a low fixed T counts twice;
//  - hysteresis: after a step, y' must fall below −T(i) (y has peaked and is falling as fast as
//    it rose) before the next step can fire — one step per oscillation of y;
//  - refractory period: a step closer than min_step_interval_s to the previous one is ignored;
//  - walking gate: steps are only counted within a rhythm: gate_steps consecutive candidate
//    steps, each within max_step_interval_s of the previous one, open the gate and are then all
//    reported at once (retroactively, with their own times); while walking, each step within
//    max_step_interval_s of the previous is reported immediately; a longer pause closes the gate.
//    This removes isolated detections from picking the phone up, putting it away or a bump
//    on a table, at the cost of losing walking bouts shorter than gate_steps steps.
//
// Accuracy (docs/accuracy.md "## Step detection", tests/nav/step_detector_oxford_test.cc):
// step-count error with the defaults −0.6 % .. +0.3 % on each of the six Oxford validation walks
// (user1, six carrying positions, 326–346 steps each), with Thesis() −0.6 % .. +1.2 %; the data
// set authors' own algorithm: −7.2 % .. +46.1 %.
//
// Streaming: samples are pushed in time order, step events come out as soon as they are known
// (the detection sample lies 0.1–0.2 s after the Oxford ground-truth device's step time, and
// is reported by the Update whose input passes that grid time; when the walking gate opens, the
// gated steps come out together, the oldest gate_steps − 1 steps late, each with its own time).
// Allocation-free per sample; Update never throws (non-finite samples, duplicates and late samples
// are dropped by the resampler and counted).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "apmap/core/butterworth.h"
#include "apmap/core/resampler.h"

namespace apmap::nav {

struct StepDetectorSettings {
  // --- thesis pipeline (§6.2, §6.4) ---------------------------------------------------------
  // Resampling rate f_s (Hz). Valid [4, 1000] and > 2 · cutoff_hz. Thesis: 20 Hz.
  double rate_hz = 20.0;
  // Input gaps longer than this (s) are not interpolated across: the grid and the filter
  // restart (core/resampler.h). Valid (0, 10] and ≥ 1 / rate_hz.
  double max_gap_s = 0.5;
  // Butterworth order. Valid 1..8. Thesis: 4.
  int filter_order = 4;
  // Low-pass cutoff f_c (Hz). Valid (0, rate_hz / 2). Thesis: 2 Hz ("users do not walk faster
  // than two steps per second").
  double cutoff_hz = 2.0;
  // Threshold T on y' (m/s³). Valid (0, 1000]. With the adaptive threshold on, this is its
  // floor. Default 4: the peak slope of a 0.5 m/s² oscillation of |a| at 1.3 steps/s
  // (2π · 1.3 · 0.5 ≈ 4), i.e. smaller motions than body sway and shuffling on the spot are not
  // steps; normal walking has peak slopes of 10–45 m/s³ (Oxford walks, every position), a phone
  // at rest < 0.5 m/s³. Thesis(): 5 m/s³ (see there).
  double threshold_mps3 = 4.0;

  // --- options (off in Thesis()) -----------------------------------------------------------
  // Adaptive threshold fraction f: T(i) = max(threshold_mps3, f · √2 · RMS of y' over the last
  // adaptive_window_s). Valid [0, 1); 0 = off. Default 0.25: a quarter of the typical peak
  // slope — the smaller of alternating left/right steps (thesis Fig. 6.4) stays above it (their
  // peak ratio is 0.5 median, 0.4 in the worst tenth, in the Oxford front-pocket walks; the
  // threshold is then ≈ 0.2 of the larger peak), slope bumps within one step do not.
  double adaptive_threshold_fraction = 0.25;
  // Window of the RMS for the adaptive threshold (s). Valid (0, 30]. Default 4 s: about seven
  // steps, long enough to average left and right steps, short enough to follow a change of pace.
  double adaptive_window_s = 4.0;
  // Hysteresis: after a step, y' must go below −T(i) before the next step. Default on.
  bool hysteresis = true;
  // Refractory period (s): a candidate closer than this to the previous candidate is ignored.
  // Valid [0, max_step_interval_s); 0 = off. Default 0.25 s (4 steps/s; the 2 Hz low-pass leaves
  // nothing at such cadences anyway, so this only removes double triggers).
  double min_step_interval_s = 0.25;
  // Walking gate (see the header comment). Default on.
  bool walking_gate = true;
  // Consecutive rhythmic candidates that open the gate. Valid 2..32. Default 8 (about 4.5 s of
  // walking): handling the phone after a walk gives bursts of detections at walking-like
  // intervals — up to 5 within 3 s at the end of the Oxford bag walk — so the gate needs more
  // than that, with margin; the cost is that a bout of fewer than 8 steps is not counted (step
  // counters in phones make the same trade). Counts on the Oxford walks are the same for any
  // value from 6 to 12 (docs/steps.md).
  int gate_steps = 8;
  // Longest interval (s) between two steps of one walking bout; also bounds the window of
  // StepEvent::magnitude_max/min. Valid (min_step_interval_s, 10]. Default 1.5 s (0.67 steps/s,
  // slower than any walking; the Oxford ground truth intervals are ≤ 1.2 s except pauses).
  double max_step_interval_s = 1.5;

  // The thesis algorithm as published: 20 Hz, 4th-order Butterworth at 2 Hz, fixed threshold,
  // no options. The thesis does not give T; 5 m/s³ is half the peak slope of the weakest
  // walking we expect (a 1 m/s² oscillation of |a| at 1.6 steps/s: 2π · 1.6 · 1 ≈ 10 m/s³),
  // leaving room for step-to-step variation, and ten times the slope noise of a phone at rest.
  static StepDetectorSettings Thesis();
};

struct StepEvent {
  double t_s = 0.0;                 // time of sample i on the resampled grid
  std::int64_t index = 0;           // i, index on the resampled grid (0 = first grid sample)
  double magnitude_max_mps2 = 0.0;  // max of y since the previous step (Weinberg a_max)
  double magnitude_min_mps2 = 0.0;  // min of y since the previous step (Weinberg a_min)
};

class StepDetector {
 public:
  // Throws std::invalid_argument on bad settings (the message names the field).
  explicit StepDetector(const StepDetectorSettings& settings = {});

  // Pushes one accelerometer sample (t_s: seconds, increasing; accel_body_mps2: specific force,
  // body frame, m/s²). Returns the number of new step events (0, 1, rarely more: when the
  // walking gate opens, or when one sample completes several grid samples), readable with
  // NewStep(k) until the next Update. Never throws, allocation-free.
  int Update(double t_s, const Eigen::Vector3d& accel_body_mps2);
  // k < value returned by the last Update; events in time order.
  const StepEvent& NewStep(int k) const;
  // Steps reported since construction / Reset().
  std::int64_t step_count() const;
  // Back to the state after construction.
  void Reset();

  const StepDetectorSettings& settings() const { return settings_; }
  // True while the walking gate is open (always true with walking_gate off, once a step fired).
  bool walking() const { return walking_; }
  // Input samples dropped (duplicate or earlier time, non-finite) and gaps that restarted.
  std::int64_t dropped_sample_count() const { return resampler_.dropped_count(); }
  std::int64_t gap_count() const { return resampler_.gap_count(); }

 private:
  void ProcessGridSample(const GridSample<double>& sample);
  void OnCandidate(const StepEvent& event);
  void Report(const StepEvent& event);

  StepDetectorSettings settings_;
  UniformResampler resampler_;
  ButterworthLowPass filter_;

  // Derivative and detection state.
  bool has_previous_ = false;  // y(i−1) valid in this segment
  double previous_y_ = 0.0;
  bool has_previous_slope_ = false;
  double previous_slope_ = 0.0;
  bool armed_ = true;

  // RMS of y' over the adaptive window (ring of y'², running sum re-summed once per lap).
  std::vector<double> slope_squares_;
  std::size_t slope_head_ = 0;
  double slope_square_sum_ = 0.0;

  // Recent y for the event extrema (ring, newest at y_head_ − 1).
  std::vector<double> recent_y_;
  std::size_t y_head_ = 0;
  std::int64_t y_count_ = 0;  // grid samples seen (index of the next one)

  // Candidates and the walking gate.
  bool has_candidate_ = false;
  double last_candidate_t_s_ = 0.0;
  std::int64_t last_candidate_index_ = -1;
  bool walking_ = false;
  std::vector<StepEvent> pending_;
  int pending_count_ = 0;

  // Output of the current Update.
  std::vector<StepEvent> new_steps_;
  int new_step_count_ = 0;
  std::int64_t step_count_ = 0;
};

}  // namespace apmap::nav
