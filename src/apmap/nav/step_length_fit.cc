#include "apmap/nav/step_length_fit.h"

#include "apmap/core/golden_section.h"
#include "apmap/core/statistics.h"

namespace apmap::nav {

StepLengthFit FitConstantStepLength(const std::vector<RecordedWalk>& walks,
                                    NavigatorSettings settings, const StepLengthFitSettings& fit,
                                    const std::function<void(int)>& progress) {
  settings.tracker.step_length.model = StepLengthSettings::Model::kConstant;
  const auto median_at = [&](double length_m) {
    settings.tracker.step_length.constant_m = length_m;
    return Quantile(PooledErrors(EvaluateWalks(walks, settings)), 0.5);
  };
  const GoldenSectionResult best =
      MinimizeGoldenSection(median_at, fit.min_m, fit.max_m, fit.iterations, progress);
  return {best.x, best.evaluations};
}

}  // namespace apmap::nav
