#include "raytracer/cone.h"

#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace rt {

Cone::Cone(const SceneVec3& base, const SceneVec3& apex, const SceneNumber& radius, const Material* material)
    : CappedQuadricOf<Cone>("cone", "apex", base, apex, radius, material) {
    setCaps(m_radius2, exact::Rational(-1));
}

// The gradient of a.a (|w|^2 a.a - (w.a)^2) - r^2 (a.a - w.a)^2, which points outward.
glm::dvec3 Cone::sideNormal(const glm::dvec3& w) const {
    const double wa = glm::dot(w, m_axis);
    return m_axis2 * (2 * m_axis2 * w - 2 * wa * m_axis) + 2 * m_radius2Double * (m_axis2 - wa) * m_axis;
}

}  // namespace rt
