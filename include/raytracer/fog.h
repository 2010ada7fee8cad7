#pragma once

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>

#include "raytracer/exact.h"
#include "raytracer/hit.h"
#include "raytracer/material.h"
#include "raytracer/ray.h"

namespace rt {

// Linear fog (the seed's extra credit): a surface's colour c at distance z from the image plane
// becomes (1 - f) c + f color with f = clamp((z - near) / (far - near), 0, 1), before
// quantisation; the background is left as it is. z is t for an orthographic camera and t
// times the cosine between the ray and the view direction for a perspective one.
struct Fog {
    Color color;
    SceneNumber near, far;  // exactly different (the parser checks)

    // The bytes of the fogged colour. surface is the hit's colour before quantisation;
    // exactSurface, when the surface colour is a scene colour as written (flat shading), makes
    // the bytes exact for rays whose z is their t (parallel rays): decided from error bounds,
    // or exactly where those cannot. Otherwise they are rounded from doubles.
    std::array<uint8_t, 3> bytes(const Ray& ray, const Hit& hit, float tmin, const glm::dvec3& viewDirection,
                                 const glm::dvec3& surface, const Color* exactSurface) const;
};

}  // namespace rt
