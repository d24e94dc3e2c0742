#include "apmap/core/butterworth.h"

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include "apmap/core/units.h"

namespace apmap {

ButterworthLowPass::ButterworthLowPass(const ButterworthSettings& settings) : settings_(settings) {
  if (settings.order < 1 || settings.order > kMaxOrder) {
    throw std::invalid_argument("ButterworthSettings.order must be in 1.." +
                                std::to_string(kMaxOrder) + ", got " +
                                std::to_string(settings.order));
  }
  if (!(settings.rate_hz > 0.0 && settings.rate_hz <= 1e9)) {
    throw std::invalid_argument("ButterworthSettings.rate_hz must be in (0, 1e9], got " +
                                std::to_string(settings.rate_hz));
  }
  if (!(settings.cutoff_hz > 0.0 && settings.cutoff_hz < 0.5 * settings.rate_hz)) {
    throw std::invalid_argument("ButterworthSettings.cutoff_hz must be in (0, rate_hz / 2), got " +
                                std::to_string(settings.cutoff_hz));
  }
  const int n = settings.order;
  const double k = std::tan(kPi * settings.cutoff_hz / settings.rate_hz);
  const double k2 = k * k;
  section_count_ = 0;
  for (int pair = 0; pair < n / 2; ++pair) {
    const double zeta = std::sin(kPi * (2.0 * pair + 1.0) / (2.0 * n));
    const double a0 = 1.0 + 2.0 * zeta * k + k2;
    SecondOrderSection& s = sections_[static_cast<std::size_t>(section_count_++)];
    s.b0 = k2 / a0;
    s.b1 = 2.0 * k2 / a0;
    s.b2 = k2 / a0;
    s.a1 = 2.0 * (k2 - 1.0) / a0;
    s.a2 = (1.0 - 2.0 * zeta * k + k2) / a0;
  }
  if (n % 2 == 1) {
    SecondOrderSection& s = sections_[static_cast<std::size_t>(section_count_++)];
    s.b0 = k / (1.0 + k);
    s.b1 = k / (1.0 + k);
    s.b2 = 0.0;
    s.a1 = (k - 1.0) / (k + 1.0);
    s.a2 = 0.0;
  }
  Reset();
}

double ButterworthLowPass::Update(double x) {
  if (!std::isfinite(x)) {
    ++rejected_count_;
    return last_output_;
  }
  if (!initialised_) ResetSteadyState(x);
  double v = x;
  for (int i = 0; i < section_count_; ++i) {
    const SecondOrderSection& s = sections_[static_cast<std::size_t>(i)];
    std::array<double, 2>& z = state_[static_cast<std::size_t>(i)];
    const double y = s.b0 * v + z[0];
    z[0] = s.b1 * v - s.a1 * y + z[1];
    z[1] = s.b2 * v - s.a2 * y;
    v = y;
  }
  last_output_ = v;
  return v;
}

void ButterworthLowPass::Reset() {
  for (auto& z : state_) z = {0.0, 0.0};
  last_output_ = 0.0;
  initialised_ = settings_.initial_state == FilterInitialState::kZero;
}

void ButterworthLowPass::ResetSteadyState(double x0) {
  // Steady state of TDF-II with constant input x0 and output x0 (DC gain 1 per section):
  //   s2 = (b2 − a2) x0,  s1 = (b1 − a1) x0 + s2.
  for (int i = 0; i < section_count_; ++i) {
    const SecondOrderSection& s = sections_[static_cast<std::size_t>(i)];
    std::array<double, 2>& z = state_[static_cast<std::size_t>(i)];
    z[1] = (s.b2 - s.a2) * x0;
    z[0] = (s.b1 - s.a1) * x0 + z[1];
  }
  last_output_ = x0;
  initialised_ = true;
}

TransferFunction ButterworthLowPass::DirectForm() const {
  TransferFunction tf;
  tf.b = {1.0};
  tf.a = {1.0};
  auto multiply = [](const std::vector<double>& p, const std::vector<double>& q) {
    std::vector<double> r(p.size() + q.size() - 1, 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (std::size_t j = 0; j < q.size(); ++j) r[i + j] += p[i] * q[j];
    }
    return r;
  };
  for (int i = 0; i < section_count_; ++i) {
    const SecondOrderSection& s = sections_[static_cast<std::size_t>(i)];
    const bool first_order = s.b2 == 0.0 && s.a2 == 0.0;
    if (first_order) {
      tf.b = multiply(tf.b, {s.b0, s.b1});
      tf.a = multiply(tf.a, {1.0, s.a1});
    } else {
      tf.b = multiply(tf.b, {s.b0, s.b1, s.b2});
      tf.a = multiply(tf.a, {1.0, s.a1, s.a2});
    }
  }
  return tf;
}

double ButterworthLowPass::Magnitude(double frequency_hz) const {
  const double omega = 2.0 * kPi * frequency_hz / settings_.rate_hz;
  const std::complex<double> z1 = std::polar(1.0, -omega);  // z⁻¹
  const std::complex<double> z2 = z1 * z1;
  double magnitude = 1.0;
  for (int i = 0; i < section_count_; ++i) {
    const SecondOrderSection& s = sections_[static_cast<std::size_t>(i)];
    const std::complex<double> num = s.b0 + s.b1 * z1 + s.b2 * z2;
    const std::complex<double> den = 1.0 + s.a1 * z1 + s.a2 * z2;
    magnitude *= std::abs(num) / std::abs(den);
  }
  return magnitude;
}

double ButterworthLowPass::MagnitudeDb(double frequency_hz) const {
  return 20.0 * std::log10(Magnitude(frequency_hz));
}

}  // namespace apmap
