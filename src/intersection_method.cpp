#include "raytracer/intersection_method.h"

#include <array>
#include <utility>

#include "raytracer/sphere.h"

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

RayArithmetic arithmeticOf(IntersectionMethod method) {
    switch (method) {
        case IntersectionMethod::FloatAlgebraic: return {false, true, floatAlgebraicSphereRoots};
        case IntersectionMethod::DoubleAlgebraic: return {false, false, doubleAlgebraicSphereRoots};
        case IntersectionMethod::FloatGeometric: return {false, true, floatGeometricSphereRoots};
        case IntersectionMethod::DoubleGeometric: return {false, false, doubleGeometricSphereRoots};
        case IntersectionMethod::Robust: return {false, false, nullptr};
        case IntersectionMethod::Exact: break;
    }
    return {true, false, nullptr};
}

}  // namespace rt
