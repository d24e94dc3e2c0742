// The AP localisation methods by name (what `apmap locate --method` and aps.csv's `method`
// column say), and which of them the site prior and negative information apply to.
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace apmap::locate {

enum class Method {
  kField,          // "field": RSSI-field peak near the survey, joint beyond it (field_estimator.h)
  kThesis,         // "thesis"
  kLogLikelihood,  // "loglik"
  kJoint,          // "joint"
  kCentroid,       // "centroid": ichnaea-weighted centroid of every reading
  kTopCentroid,    // "centroid10": ichnaea-weighted centroid of the 10 strongest readings
  kStrongest,      // "strongest"
  kBbox            // "bbox"
};

// The default for `apmap locate` (see docs/locate.md for why).
inline constexpr Method kDefaultMethod = Method::kField;

std::string_view MethodName(Method method);
std::optional<Method> MethodFromName(std::string_view name);
// Every method, in the order above (for evaluations that run them all).
std::span<const Method> AllMethods();
// The baselines a new method has to beat (issue 8): strongest sample and top-10 centroid.
inline bool IsBaseline(Method m) { return m == Method::kStrongest || m == Method::kTopCentroid; }
// Methods with a joint (x, y, C, n) fit inside: the site prior and negative information apply.
inline bool UsesJoint(Method m) { return m == Method::kJoint || m == Method::kField; }
// The grid methods, which need LocateSettings::min_measurements readings (else fallback).
inline bool IsGridMethod(Method m) {
  return m == Method::kThesis || m == Method::kLogLikelihood || m == Method::kJoint;
}

}  // namespace apmap::locate
