// Butterworth low-pass filter designed at run time (any order 1..8, cutoff, sample rate) by the
// bilinear transform with prewarping, run as a cascade of second-order sections (thesis §6.2
// uses order 4, 2 Hz, 20 Hz for step detection).
//
// Design. The analog Butterworth prototype of order N has its poles on the unit circle,
//   s_k = exp(iπ(2k + N + 1) / (2N)),   k = 0 .. N−1,
// i.e. conjugate pairs with damping ζ_k = sin(π(2k + 1) / (2N)) and, for odd N, one real pole at
// s = −1. The cutoff is prewarped, K = tan(π f_c / f_s), so that the digital filter has exactly
// |H| = 1/√2 (−3.0103 dB) at f_c, and s = (1/K)(1 − z⁻¹)/(1 + z⁻¹) maps each analog section to
//   H_k(z) = K²(1 + 2z⁻¹ + z⁻²) / [(1 + 2ζK + K²) + 2(K² − 1)z⁻¹ + (1 − 2ζK + K²)z⁻²]
// and the real pole to H(z) = K(1 + z⁻¹) / [(1 + K) + (K − 1)z⁻¹]. Every section has DC gain 1.
// The direct-form transfer function b(z)/a(z) is the product of the sections (exposed for tests
// and plots; running the filter in direct form is numerically poor for high orders or low
// cutoffs, hence the cascade). Reference: Oppenheim & Schafer, Discrete-Time Signal Processing,
// §7.1 (bilinear transform, prewarping).
//
// Each section runs in transposed direct form II. Update is allocation-free and never throws; a
// non-finite input is rejected (output = previous output, state unchanged, counted).
// Initial state: zero (the textbook filter: a constant input x0 rises from 0 with a transient) or
// steady state at the first input (the filter behaves as if that input had been applied forever:
// a phone at rest at 9.81 m/s² gives 9.81 from the first sample, no start transient).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace apmap {

enum class FilterInitialState {
  kZero,                    // all section states 0
  kSteadyStateFirstSample,  // first Update(x) sets every state to the steady state of input x
};

struct ButterworthSettings {
  // Filter order N. Valid 1..ButterworthLowPass::kMaxOrder (8); higher orders need a
  // longer cascade and are not useful at the rates apmap filters (their delay grows with N).
  int order = 4;
  // −3 dB cutoff f_c (Hz). Valid 0 < f_c < rate_hz / 2 (the bilinear transform maps f_s/2 to
  // infinity; f_c ≥ f_s/2 has no digital low-pass equivalent). Thesis §6.2: 2 Hz.
  double cutoff_hz = 2.0;
  // Sample rate f_s (Hz) of the uniform input. Valid (0, 1e9]. Thesis §6.2: 20 Hz.
  double rate_hz = 20.0;
  FilterInitialState initial_state = FilterInitialState::kSteadyStateFirstSample;
};

// One biquad: y = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²) x. A first-order section has
// b2 = a2 = 0.
struct SecondOrderSection {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0;
  double a1 = 0.0, a2 = 0.0;
};

// Direct-form coefficients, highest power of z⁻¹ last: b[0] + b[1] z⁻¹ + ..., a[0] = 1.
struct TransferFunction {
  std::vector<double> b;
  std::vector<double> a;
};

class ButterworthLowPass {
 public:
  static constexpr int kMaxOrder = 8;
  static constexpr int kMaxSections = (kMaxOrder + 1) / 2;

  // Throws std::invalid_argument naming the bad field.
  explicit ButterworthLowPass(const ButterworthSettings& settings = {});

  // Filters one sample (uniform rate). Never throws, allocation-free.
  double Update(double x);

  // Back to the initial state chosen in the settings (kZero: zeros; kSteadyStateFirstSample:
  // the next Update initialises).
  void Reset();
  // Sets the state as if the constant x0 had been the input forever (next output for input x0
  // is x0). Used by the step detector after a gap in the input.
  void ResetSteadyState(double x0);

  const ButterworthSettings& settings() const { return settings_; }
  int section_count() const { return section_count_; }
  const SecondOrderSection& section(int k) const { return sections_[static_cast<std::size_t>(k)]; }
  // The cascade multiplied out (order + 1 coefficients each).
  TransferFunction DirectForm() const;
  // |H(e^{i 2π f / f_s})| at frequency f (Hz), from the sections; and in dB (20 log10).
  double Magnitude(double frequency_hz) const;
  double MagnitudeDb(double frequency_hz) const;

  std::int64_t rejected_count() const { return rejected_count_; }  // non-finite inputs

 private:
  ButterworthSettings settings_;
  int section_count_ = 0;
  std::array<SecondOrderSection, kMaxSections> sections_{};
  std::array<std::array<double, 2>, kMaxSections> state_{};  // TDF-II s1, s2 per section
  bool initialised_ = false;
  double last_output_ = 0.0;
  std::int64_t rejected_count_ = 0;
};

}  // namespace apmap
