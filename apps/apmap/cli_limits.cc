#include "cli_limits.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

#include "cli_common.h"

namespace apmap::cli {

CLI::Validator InRange(double min, double max, const std::string& unit) {
  const std::string range =
      fmt::format("[{:g}, {:g}]{}{}", min, max, unit.empty() ? "" : " ", unit);
  return CLI::Validator(
      [min, max, range](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size()) {
          return fmt::format("{:.40} is not a number", text);
        }
        if (!(value >= min && value <= max)) return fmt::format("{:.40} is not in {}", text, range);
        return {};
      },
      range);
}

void RequireWithinBudget(double amount, double budget, const std::string& what) {
  if (amount <= budget) return;
  throw CommandError(
      fmt::format("{} = {:.3g} exceeds the budget of {:.3g} (docs/cli.md)", what, amount, budget),
      2);
}

}  // namespace apmap::cli
