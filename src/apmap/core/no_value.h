// How apmap says "no value" (issue 9: one convention instead of kNoValue, kNoValue, kNaN, kNone,
// kNoValue). A real-valued quantity that is absent — not estimated, not in the file, undefined
// for the data (a median of nothing) — is a quiet NaN, spelt kNoValue and tested with HasValue.
// NaN and not a sentinel number because every real number can be a value somewhere (−999 dBm is
// absurd, −1 m is a coordinate), and because arithmetic on a missing value then stays missing
// instead of quietly producing a plausible number. Writers print it as an empty field; readers
// turn an empty field into it. A quantity that can be absent *and* must be told apart from
// "present but not finite" uses std::optional instead.
#pragma once

#include <cmath>
#include <limits>

namespace apmap {

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

inline bool HasValue(double v) { return !std::isnan(v); }

}  // namespace apmap
