#pragma once
// The -intersect methods: how a ray is intersected with a sphere. The default is exact; the
// others exist so the benchmark can measure what exactness costs and what the textbook
// formulas get wrong. A benchmark concern, outside the core: each is a setting of the core's
// RayArithmetic (ray_arithmetic.h), and the textbook formulas live in intersection_method.cpp.

#include <optional>
#include <string_view>

#include "raytracer/ray_arithmetic.h"

namespace rt {

enum class IntersectionMethod {
    FloatAlgebraic,   // textbook b^2 - 4ac in single precision (what the course's samples did)
    DoubleAlgebraic,  // textbook b^2 - 4ac in double precision
    FloatGeometric,   // textbook closest-approach |L|^2 - tca^2, single precision
    DoubleGeometric,  // textbook closest-approach |L|^2 - tca^2, double precision
    Robust,           // Ray Tracing Gems ch. 7 perpendicular form and stable root, double
    Exact,            // Robust with a rigorous error bound, settled exactly where it is unsure
};

std::optional<IntersectionMethod> intersectionMethodFromName(std::string_view name);
std::string_view intersectionMethodName(IntersectionMethod method);
// The arithmetic that a camera's rays are intersected with under the method.
RayArithmetic arithmeticOf(IntersectionMethod method);

}  // namespace rt
