#pragma once

#include <glm/vec3.hpp>

#include "raytracer/scene_number.h"

namespace rt {

// A light infinitely far away: it shines along direction, with the same colour everywhere.
// The direction towards it is -normalize(direction) (the course's light.h).
struct DirectionalLight {
    SceneVec3 direction;  // as written
    SceneVec3 color;
    glm::dvec3 towardLight{0.0};  // unit
    glm::dvec3 colorValue{0.0};
};

// Throws std::invalid_argument for a zero direction.
DirectionalLight makeDirectionalLight(const SceneVec3& direction, const SceneVec3& color);

}  // namespace rt
