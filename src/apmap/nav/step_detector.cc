#include "apmap/nav/step_detector.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace apmap::nav {
namespace {

void Require(bool ok, const std::string& field, const std::string& range, double value) {
  if (!ok) {
    throw std::invalid_argument("StepDetectorSettings." + field + " must be " + range + ", got " +
                                std::to_string(value));
  }
}

const StepDetectorSettings& Validated(const StepDetectorSettings& s) {
  Require(s.rate_hz >= 4.0 && s.rate_hz <= 1000.0, "rate_hz", "in [4, 1000]", s.rate_hz);
  Require(s.max_gap_s > 0.0 && s.max_gap_s <= 10.0 && s.max_gap_s * s.rate_hz >= 1.0, "max_gap_s",
          "in (0, 10] and >= 1 / rate_hz", s.max_gap_s);
  Require(s.filter_order >= 1 && s.filter_order <= ButterworthLowPass::kMaxOrder, "filter_order",
          "in 1..8", s.filter_order);
  Require(s.cutoff_hz > 0.0 && s.cutoff_hz < 0.5 * s.rate_hz, "cutoff_hz", "in (0, rate_hz / 2)",
          s.cutoff_hz);
  Require(s.threshold_mps3 > 0.0 && s.threshold_mps3 <= 1000.0, "threshold_mps3", "in (0, 1000]",
          s.threshold_mps3);
  Require(s.adaptive_threshold_fraction >= 0.0 && s.adaptive_threshold_fraction < 1.0,
          "adaptive_threshold_fraction", "in [0, 1)", s.adaptive_threshold_fraction);
  Require(s.adaptive_window_s > 0.0 && s.adaptive_window_s <= 30.0, "adaptive_window_s",
          "in (0, 30]", s.adaptive_window_s);
  Require(s.max_step_interval_s > 0.0 && s.max_step_interval_s <= 10.0, "max_step_interval_s",
          "in (0, 10]", s.max_step_interval_s);
  Require(s.min_step_interval_s >= 0.0 && s.min_step_interval_s < s.max_step_interval_s,
          "min_step_interval_s", "in [0, max_step_interval_s)", s.min_step_interval_s);
  Require(s.gate_steps >= 2 && s.gate_steps <= 32, "gate_steps", "in 2..32", s.gate_steps);
  return s;
}

ResamplerSettings MakeResamplerSettings(const StepDetectorSettings& s) {
  ResamplerSettings r;
  r.rate_hz = s.rate_hz;
  r.max_gap_s = s.max_gap_s;
  return r;
}

ButterworthSettings MakeFilterSettings(const StepDetectorSettings& s) {
  ButterworthSettings f;
  f.order = s.filter_order;
  f.cutoff_hz = s.cutoff_hz;
  f.rate_hz = s.rate_hz;
  f.initial_state = FilterInitialState::kSteadyStateFirstSample;
  return f;
}

std::size_t SamplesIn(double duration_s, double rate_hz) {
  return static_cast<std::size_t>(std::max(1.0, std::round(duration_s * rate_hz)));
}

}  // namespace

StepDetectorSettings StepDetectorSettings::Thesis() {
  StepDetectorSettings s;
  s.rate_hz = 20.0;
  s.filter_order = 4;
  s.cutoff_hz = 2.0;
  s.threshold_mps3 = 5.0;
  s.adaptive_threshold_fraction = 0.0;
  s.hysteresis = false;
  s.min_step_interval_s = 0.0;
  s.walking_gate = false;
  return s;
}

StepDetector::StepDetector(const StepDetectorSettings& settings)
    : settings_(Validated(settings)),
      resampler_(MakeResamplerSettings(settings)),
      filter_(MakeFilterSettings(settings)) {
  slope_squares_.assign(SamplesIn(settings_.adaptive_window_s, settings_.rate_hz), 0.0);
  recent_y_.assign(
      static_cast<std::size_t>(std::ceil(settings_.max_step_interval_s * settings_.rate_hz)) + 1,
      0.0);
  pending_.resize(static_cast<std::size_t>(settings_.gate_steps));
  // One Update completes at most max_output_per_push grid samples, each at most one candidate,
  // and the gate can release gate_steps − 1 pending ones on top.
  new_steps_.resize(
      static_cast<std::size_t>(resampler_.max_output_per_push() + settings_.gate_steps + 1));
  Reset();
}

void StepDetector::Reset() {
  resampler_.Reset();
  filter_.Reset();
  has_previous_ = false;
  previous_y_ = 0.0;
  has_previous_slope_ = false;
  previous_slope_ = 0.0;
  armed_ = true;
  std::fill(slope_squares_.begin(), slope_squares_.end(), 0.0);
  slope_head_ = 0;
  slope_square_sum_ = 0.0;
  std::fill(recent_y_.begin(), recent_y_.end(), 0.0);
  y_head_ = 0;
  y_count_ = 0;
  has_candidate_ = false;
  last_candidate_t_s_ = 0.0;
  last_candidate_index_ = -1;
  walking_ = false;
  pending_count_ = 0;
  new_step_count_ = 0;
  step_count_ = 0;
}

int StepDetector::Update(double t_s, const Eigen::Vector3d& accel_body_mps2) {
  new_step_count_ = 0;
  const int grid_samples = resampler_.Push(t_s, accel_body_mps2.norm());
  for (int k = 0; k < grid_samples; ++k) ProcessGridSample(resampler_.Output(k));
  return new_step_count_;
}

const StepEvent& StepDetector::NewStep(int k) const {
  return new_steps_[static_cast<std::size_t>(k)];
}

std::int64_t StepDetector::step_count() const { return step_count_; }

void StepDetector::ProcessGridSample(const GridSample<double>& sample) {
  if (sample.segment_start) {
    // Start of the log or after a gap: the filter continues as if the current |a| had been
    // there forever (no start transient from gravity); the slope across the gap is unknown.
    filter_.ResetSteadyState(sample.value);
    has_previous_ = false;
    has_previous_slope_ = false;
  }
  const double y = filter_.Update(sample.value);

  recent_y_[y_head_] = y;
  y_head_ = (y_head_ + 1) % recent_y_.size();
  ++y_count_;

  if (!has_previous_) {
    has_previous_ = true;
    previous_y_ = y;
    return;
  }
  const double slope = (y - previous_y_) * settings_.rate_hz;  // y'(i), uniform grid
  previous_y_ = y;

  // Adaptive threshold from the RMS of y' over the window.
  double threshold = settings_.threshold_mps3;
  if (settings_.adaptive_threshold_fraction > 0.0) {
    const double square = slope * slope;
    slope_square_sum_ += square - slope_squares_[slope_head_];
    slope_squares_[slope_head_] = square;
    slope_head_ = (slope_head_ + 1) % slope_squares_.size();
    if (slope_head_ == 0) {  // once per lap: exact re-sum so rounding does not accumulate
      slope_square_sum_ = 0.0;
      for (double v : slope_squares_) slope_square_sum_ += v;
    }
    const double rms =
        std::sqrt(std::max(0.0, slope_square_sum_) / static_cast<double>(slope_squares_.size()));
    threshold = std::max(threshold, settings_.adaptive_threshold_fraction * std::sqrt(2.0) * rms);
  }

  // The walking gate closes after a pause; pending candidates expire the same way.
  if (has_candidate_ && sample.t_s - last_candidate_t_s_ > settings_.max_step_interval_s) {
    walking_ = walking_ && !settings_.walking_gate;
    pending_count_ = 0;
  }

  if (settings_.hysteresis && slope < -threshold) armed_ = true;
  const bool crossed =
      has_previous_slope_ && previous_slope_ - threshold > 0.0 && slope - threshold < 0.0;
  previous_slope_ = slope;
  has_previous_slope_ = true;
  if (!crossed || !armed_) return;
  if (has_candidate_ && sample.t_s - last_candidate_t_s_ < settings_.min_step_interval_s) return;

  StepEvent event;
  event.t_s = sample.t_s;
  event.index = sample.index;
  // Extrema of y since the previous candidate, over at most the ring (max_step_interval_s).
  const std::int64_t ring = static_cast<std::int64_t>(recent_y_.size());
  const std::int64_t newest = y_count_ - 1;
  const std::int64_t oldest =
      std::max({last_candidate_index_ + 1, newest - ring + 1, std::int64_t{0}});
  double y_max = y;
  double y_min = y;
  for (std::int64_t j = oldest; j <= newest; ++j) {
    const double v = recent_y_[static_cast<std::size_t>(j % ring)];
    y_max = std::max(y_max, v);
    y_min = std::min(y_min, v);
  }
  event.magnitude_max_mps2 = y_max;
  event.magnitude_min_mps2 = y_min;

  if (settings_.hysteresis) armed_ = false;
  has_candidate_ = true;
  last_candidate_t_s_ = sample.t_s;
  last_candidate_index_ = newest;
  OnCandidate(event);
}

void StepDetector::OnCandidate(const StepEvent& event) {
  if (!settings_.walking_gate || walking_) {
    walking_ = true;
    Report(event);
    return;
  }
  // Gate closed: collect a rhythm. Expired candidates were dropped per sample above, so every
  // pending candidate is within max_step_interval_s of the next one.
  pending_[static_cast<std::size_t>(pending_count_++)] = event;
  if (pending_count_ < settings_.gate_steps) return;
  walking_ = true;
  for (int k = 0; k < pending_count_; ++k) Report(pending_[static_cast<std::size_t>(k)]);
  pending_count_ = 0;
}

void StepDetector::Report(const StepEvent& event) {
  if (new_step_count_ < static_cast<int>(new_steps_.size())) {
    new_steps_[static_cast<std::size_t>(new_step_count_++)] = event;
  }
  ++step_count_;
}

}  // namespace apmap::nav
