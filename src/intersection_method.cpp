#include "raytracer/intersection_method.h"

#include <array>
#include <utility>

#include <glm/geometric.hpp>

#include "raytracer/robust.h"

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

// Textbook algebraic form: a t^2 + b t + c = 0 with b = 2 f.d, discriminant b^2 - 4ac. It
// cancels catastrophically when |f| >> r: b^2 and 4ac are both about 4|f|^2.
template <typename T>
std::optional<SphereRoots> algebraicRoots(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& p, double radius) {
    using V = glm::vec<3, T>;
    const V f = V(o) - V(p);
    const V dir = V(d);
    const T r = static_cast<T>(radius);
    const T a = glm::dot(dir, dir);
    const T b = T(2) * glm::dot(f, dir);
    const T c = glm::dot(f, f) - r * r;
    const T disc = b * b - T(4) * a * c;
    if (disc < T(0)) return std::nullopt;
    const T root = squareRoot(disc);
    return SphereRoots{static_cast<double>((-b - root) / (T(2) * a)), static_cast<double>((-b + root) / (T(2) * a))};
}

// Textbook geometric form: the closest approach tca along the normalised direction, the
// squared distance |L|^2 - tca^2 from the centre. It cancels the same way.
template <typename T>
std::optional<SphereRoots> geometricRoots(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& p, double radius) {
    using V = glm::vec<3, T>;
    const V dir = V(d);
    const T len = glm::length(dir);
    const V unit = dir / len;
    const V L = V(p) - V(o);
    const T r = static_cast<T>(radius);
    const T tca = glm::dot(L, unit);
    const T d2 = glm::dot(L, L) - tca * tca;
    if (d2 > r * r) return std::nullopt;
    const T thc = squareRoot(r * r - d2);
    return SphereRoots{static_cast<double>((tca - thc) / len), static_cast<double>((tca + thc) / len)};
}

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
        case IntersectionMethod::FloatAlgebraic: return {false, true, algebraicRoots<float>};
        case IntersectionMethod::DoubleAlgebraic: return {false, false, algebraicRoots<double>};
        case IntersectionMethod::FloatGeometric: return {false, true, geometricRoots<float>};
        case IntersectionMethod::DoubleGeometric: return {false, false, geometricRoots<double>};
        case IntersectionMethod::Robust: return {false, false, nullptr};
        case IntersectionMethod::Exact: break;
    }
    return {true, false, nullptr};
}

}  // namespace rt
