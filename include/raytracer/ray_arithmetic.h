#pragma once

#include <optional>

#include <glm/vec3.hpp>

namespace rt {

// The two roots t0 <= t1 of a ray's sphere quadratic.
struct SphereRoots {
    double t0, t1;
};

// A sphere formula in plain floating point: the roots of origin + t direction against the
// sphere (center, radius), or none for a miss.
using SphereRootsFormula = std::optional<SphereRoots> (*)(const glm::dvec3& origin, const glm::dvec3& direction,
                                                          const glm::dvec3& center, double radius);

// How the rays of one context are intersected. The core knows only these fields; each of
// the benchmark's named methods (-intersect) is a setting of them, made at the command line.
struct RayArithmetic {
    // Every decision exact: rigorous error bounds, settled exactly where they cannot tell
    // (given an exact source). Otherwise plain floating point, rounded as it falls.
    bool exact = false;
    // Not exact, and rounding as a single-precision renderer would: its depth bytes, and the
    // plane grid's wider margins for its errors near silhouettes.
    bool singlePrecision = false;
    // Not exact: how spheres are intersected (null: the robust formula, sphere.cpp).
    SphereRootsFormula sphereRoots = nullptr;
};

}  // namespace rt
