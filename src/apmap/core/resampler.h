// Streaming resampling of event-based sensor samples onto a uniform time grid (thesis §1.4.2,
// §6.2: Android delivers sensor events at irregular times, the filters need a constant rate).
//
// Input: samples (t_j, v_j) with t_j mostly increasing. Output: grid samples at
//   g_k = t_start + k / f_s,   k = 0, 1, 2, ...
// where t_start is the time of the first accepted sample of the current segment, with values by
// linear interpolation between the two accepted samples around g_k:
//   v(g_k) = v_j + (v_{j+1} − v_j) · (g_k − t_j) / (t_{j+1} − t_j),   t_j < g_k ≤ t_{j+1}.
// A grid sample is emitted as soon as the first input sample at or after its time arrives, so the
// output lags the input by at most one input interval. A linear signal is reproduced exactly
// (up to rounding); for a smooth signal the error is at most |v''|·Δt²/8 for an input interval Δt.
//
// Policy for irregular input (decided here, relied on by nav/step_detector):
//  - Time not increasing (t_j ≤ t_{j−1}: duplicates, samples older than the last one) and
//    non-finite times or values: the sample is dropped and counted in dropped_count(). Dropping a
//    duplicate keeps the first value seen for that instant; dropping a late sample keeps the
//    output causal (a grid sample once emitted is never revised).
//  - Gaps: when t_j − t_{j−1} > max_gap_s, nothing is interpolated across the gap: the grid
//    restarts at t_j (a new segment, t_start = t_j), the first grid sample of the new segment has
//    segment_start = true, and gap_count() is incremented. A consumer holding state (a filter)
//    should re-initialise on segment_start. The very first grid sample also has segment_start.
//  - index keeps counting across segments (0 = first grid sample since construction / Reset()),
//    so it identifies a grid sample uniquely; time does not advance uniformly across a gap.
//
// Streaming and allocation-free: the output buffer holds at most floor(max_gap_s · f_s) + 1
// grid samples per Push and is allocated once at construction. Push never throws.
//
// Value may be double or a fixed-size Eigen vector (anything with +, − and * by a double).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace apmap {

struct ResamplerSettings {
  // Output rate f_s (Hz). Valid (0, 1e6]; thesis §6.2 uses 20 Hz for step detection.
  double rate_hz = 20.0;
  // Longest input interval (s) that is interpolated across; a longer one restarts the grid.
  // Valid (0, 3600] and at least one output period (1 / rate_hz). 0.5 s bridges the ~0.2 s
  // pauses Android's garbage collector causes (three seen in the Oxford walks, 0.21–0.22 s)
  // while staying shorter than one walking step (0.5–0.7 s), so a gap hides at most one step.
  double max_gap_s = 0.5;
};

// Throws std::invalid_argument naming the bad field.
void ValidateResamplerSettings(const ResamplerSettings& settings);

template <typename Value>
struct GridSample {
  double t_s = 0.0;            // grid time g_k (s, same clock as the input)
  std::int64_t index = 0;      // running grid index since construction / Reset()
  Value value{};               // interpolated value
  bool segment_start = false;  // first grid sample of a segment (after a gap or at the start)
};

template <typename Value>
class BasicUniformResampler {
 public:
  explicit BasicUniformResampler(const ResamplerSettings& settings = {}) : settings_(settings) {
    ValidateResamplerSettings(settings_);
    period_s_ = 1.0 / settings_.rate_hz;
    // Grid samples in (t_prev, t_new] with t_new − t_prev ≤ max_gap: at most floor(gap·f_s) + 1.
    capacity_ = static_cast<int>(std::floor(settings_.max_gap_s * settings_.rate_hz)) + 2;
    output_.resize(static_cast<std::size_t>(capacity_));
  }

  // Pushes one input sample. Returns the number of grid samples it completed (0, 1, ... up to
  // max_output_per_push()), readable with Output(k), k < the returned count, until the next Push.
  int Push(double t_s, const Value& value) {
    output_count_ = 0;
    if (!std::isfinite(t_s) || !IsFinite(value)) {
      ++dropped_count_;
      return 0;
    }
    if (!has_last_) {
      StartSegment(t_s, value);
      return output_count_;
    }
    if (!(t_s > last_t_s_)) {
      ++dropped_count_;
      return 0;
    }
    const double dt_s = t_s - last_t_s_;
    if (dt_s > settings_.max_gap_s) {
      ++gap_count_;
      StartSegment(t_s, value);
      return output_count_;
    }
    // Emit every grid time g with last_t < g ≤ t (computed from the segment start, not
    // accumulated, so rounding does not drift over long logs).
    while (output_count_ < capacity_) {
      const double g_s = segment_start_s_ + static_cast<double>(next_k_) * period_s_;
      if (g_s > t_s) break;
      const double w = (g_s - last_t_s_) / dt_s;
      Emit(g_s, last_value_ + (value - last_value_) * w, false);
    }
    last_t_s_ = t_s;
    last_value_ = value;
    return output_count_;
  }

  const GridSample<Value>& Output(int k) const { return output_[static_cast<std::size_t>(k)]; }

  // Back to the state after construction (counters cleared).
  void Reset() {
    has_last_ = false;
    output_count_ = 0;
    next_index_ = 0;
    dropped_count_ = 0;
    gap_count_ = 0;
  }

  const ResamplerSettings& settings() const { return settings_; }
  int max_output_per_push() const { return capacity_; }
  std::int64_t dropped_count() const { return dropped_count_; }  // non-increasing / non-finite
  std::int64_t gap_count() const { return gap_count_; }          // grid restarts after gaps
  std::int64_t grid_count() const { return next_index_; }        // grid samples emitted so far

 private:
  static bool IsFinite(double v) { return std::isfinite(v); }
  template <typename Derived>
  static bool IsFinite(const Eigen::MatrixBase<Derived>& v) {
    return v.allFinite();
  }

  void StartSegment(double t_s, const Value& value) {
    has_last_ = true;
    segment_start_s_ = t_s;
    next_k_ = 0;
    Emit(t_s, value, true);
    last_t_s_ = t_s;
    last_value_ = value;
  }

  void Emit(double t_s, const Value& value, bool segment_start) {
    GridSample<Value>& out = output_[static_cast<std::size_t>(output_count_++)];
    out.t_s = t_s;
    out.index = next_index_++;
    out.value = value;
    out.segment_start = segment_start;
    ++next_k_;
  }

  ResamplerSettings settings_;
  double period_s_ = 0.0;
  int capacity_ = 0;
  std::vector<GridSample<Value>> output_;
  int output_count_ = 0;
  bool has_last_ = false;
  double last_t_s_ = 0.0;
  Value last_value_{};
  double segment_start_s_ = 0.0;
  std::int64_t next_k_ = 0;
  std::int64_t next_index_ = 0;
  std::int64_t dropped_count_ = 0;
  std::int64_t gap_count_ = 0;
};

using UniformResampler = BasicUniformResampler<double>;
using UniformResampler3d = BasicUniformResampler<Eigen::Vector3d>;

}  // namespace apmap
