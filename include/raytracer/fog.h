#pragma once

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>

#include "raytracer/exact.h"
#include "raytracer/hit.h"
#include "raytracer/material.h"
#include "raytracer/ray.h"

namespace rt {

class LazyExactHit;
class Shader;

// Linear fog (the seed's extra credit): a surface's colour c at distance z from the image plane
// becomes (1 - f) c + f color with f = clamp((z - near) / (far - near), 0, 1), before
// quantisation; the background is left as it is. z is t for an orthographic camera and t
// times the cosine between the ray and the view direction for a perspective one.
struct Fog {
    Color color;
    SceneNumber near, far;  // exactly different (the parser checks)

    // The bytes of a hit's fogged colour: its surface colour as shader gives it (flat if no
    // normal is needed, else shaded, black for a hidden back face; exactHit: the hit's exact
    // state, shared with the pixel's other images). For exact rays the bytes
    // are exact: decided from error bounds, or exactly where those cannot (for a shaded colour,
    // as exact as the shader's: see exact_shading.h). Otherwise they are rounded from doubles.
    std::array<uint8_t, 3> bytes(const Shader& shader, bool needNormal, const Ray& ray, const Hit& hit,
                                 const glm::dvec3& normal, LazyExactHit& exactHit,
                                 const glm::dvec3& viewDirection) const;
};

}  // namespace rt
