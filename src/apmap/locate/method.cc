#include "apmap/locate/method.h"

#include <utility>

namespace apmap::locate {
namespace {

constexpr std::pair<Method, std::string_view> kMethodNames[] = {
    {Method::kField, "field"},          {Method::kThesis, "thesis"},
    {Method::kLogLikelihood, "loglik"}, {Method::kJoint, "joint"},
    {Method::kCentroid, "centroid"},    {Method::kTopCentroid, "centroid10"},
    {Method::kStrongest, "strongest"},  {Method::kBbox, "bbox"}};
constexpr Method kAllMethods[] = {Method::kField,     Method::kThesis,   Method::kLogLikelihood,
                                  Method::kJoint,     Method::kCentroid, Method::kTopCentroid,
                                  Method::kStrongest, Method::kBbox};

}  // namespace

std::string_view MethodName(Method method) {
  for (const auto& [m, name] : kMethodNames) {
    if (m == method) return name;
  }
  return "unknown";
}

std::span<const Method> AllMethods() { return kAllMethods; }

std::optional<Method> MethodFromName(std::string_view name) {
  for (const auto& [m, n] : kMethodNames) {
    if (n == name) return m;
  }
  return std::nullopt;
}

}  // namespace apmap::locate
