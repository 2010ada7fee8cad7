#include "raytracer/intersection_method.h"

#include <array>
#include <utility>

namespace rt {

namespace {

constexpr std::array<std::pair<IntersectionMethod, std::string_view>, 6> kNames{{
    {IntersectionMethod::FloatAlgebraic, "float-algebraic"},
    {IntersectionMethod::DoubleAlgebraic, "double-algebraic"},
    {IntersectionMethod::FloatGeometric, "float-geometric"},
    {IntersectionMethod::DoubleGeometric, "double-geometric"},
    {IntersectionMethod::Robust, "robust"},
    {IntersectionMethod::Exact, "exact"},
}};

}  // namespace

std::optional<IntersectionMethod> intersectionMethodFromName(std::string_view name) {
    for (const auto& [method, n] : kNames)
        if (n == name) return method;
    return std::nullopt;
}

std::string_view intersectionMethodName(IntersectionMethod method) {
    for (const auto& [m, n] : kNames)
        if (m == method) return n;
    return "unknown";
}

}  // namespace rt
