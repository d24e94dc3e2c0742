// Limits of the command line (docs/cli.md): the range check every numeric option gets, and the
// budgets of work whose size is known before it starts. Both are command-line errors (exit 2)
// with a short message; numbers in messages are printed with %g (never 309 digits).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace apmap::cli {

// CLI11 check: the value (each value of a list option) is a number in [min, max]; otherwise
// "<value> is not in [min, max] <unit>" (or "... is not a number"). unit may be empty.
CLI::Validator InRange(double min, double max, const std::string& unit = "");

// Budgets, each about a minute to ten minutes of one core of the development machine or about
// 2 GB of memory (measurements in docs/cli.md).
inline constexpr double kMaxSimulatedImuSamples = 1e7;  // simulate imu: duration × rate
inline constexpr double kMaxInsSteps = 1e9;    // simulate ins: runs × variants × duration × rate
inline constexpr double kMaxAllanWork = 1e11;  // allan: samples × τ values × axes

// CommandError (exit 2) "<what> = <amount> exceeds the budget of <budget> (docs/cli.md)" when
// amount > budget.
void RequireWithinBudget(double amount, double budget, const std::string& what);

}  // namespace apmap::cli
