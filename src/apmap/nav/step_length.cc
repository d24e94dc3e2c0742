#include "apmap/nav/step_length.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace apmap::nav {

namespace {
void Require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("StepLengthSettings: ") + what);
}
}  // namespace

StepLengthSettings StepLengthSettings::Thesis() {
  StepLengthSettings s;
  s.model = Model::kConstant;
  s.constant_m = 0.9;  // §8.1
  return s;
}

void StepLengthSettings::Validate() const {
  Require(model == Model::kConstant || model == Model::kWeinberg, "unknown model");
  Require(std::isfinite(constant_m) && constant_m > 0.0 && constant_m <= 3.0,
          "constant_m must be in (0, 3]");
  Require(std::isfinite(weinberg_k) && weinberg_k > 0.0 && weinberg_k <= 5.0,
          "weinberg_k must be in (0, 5]");
  Require(std::isfinite(min_m) && min_m > 0.0, "min_m must be > 0");
  Require(std::isfinite(max_m) && max_m >= min_m, "max_m must be >= min_m");
}

StepLengthModel::StepLengthModel(const StepLengthSettings& settings) : settings_(settings) {
  settings_.Validate();
}

double StepLengthModel::LengthM(const StepEvent& step) const {
  if (settings_.model == StepLengthSettings::Model::kConstant) return settings_.constant_m;
  const double swing = step.magnitude_max_mps2 - step.magnitude_min_mps2;
  if (!std::isfinite(swing) || swing <= 0.0) return settings_.min_m;
  return std::clamp(settings_.weinberg_k * std::sqrt(std::sqrt(swing)), settings_.min_m,
                    settings_.max_m);
}

}  // namespace apmap::nav
