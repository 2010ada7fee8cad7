#include "raytracer/light.h"

#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace rt {

DirectionalLight makeDirectionalLight(const SceneVec3& direction, const SceneVec3& color) {
    DirectionalLight light{direction, color, glm::dvec3(0.0), glm::dvec3(color.x.value, color.y.value, color.z.value)};
    const glm::dvec3 d(direction.x.value, direction.y.value, direction.z.value);
    const double length = std::sqrt(glm::dot(d, d));
    if (!(length > 0)) throw std::invalid_argument("light direction must not be zero");
    light.towardLight = -d / length;
    return light;
}

}  // namespace rt
