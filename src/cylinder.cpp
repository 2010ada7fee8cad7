#include "raytracer/cylinder.h"

#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace rt {

Cylinder::Cylinder(const SceneVec3& base, const SceneVec3& top, const SceneNumber& radius, const Material* material)
    : CappedQuadricOf<Cylinder>("cylinder", "top", base, top, radius, material) {
    setCaps(m_radius2, m_radius2);
}

glm::dvec3 Cylinder::sideNormal(const glm::dvec3& w) const {
    return w - (glm::dot(w, m_axis) / m_axis2) * m_axis;  // the radial direction
}

}  // namespace rt
