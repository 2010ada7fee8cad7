#include "raytracer/cylinder.h"

#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace rt {

Cylinder::Cylinder(const SceneVec3& base, const SceneVec3& top, const SceneNumber& radius, const Material* material)
    : CappedQuadric(base, top, material) {
    if (m_exactAxis2 == 0) throw std::invalid_argument("cylinder base and top must differ");
    const exact::Rational r = exact::toRational(radius);
    if (r <= 0) throw std::invalid_argument("cylinder radius must be positive");
    m_radius2 = r * r;
    m_radius2Double = m_radius2.get_d();
    setCaps(m_radius2, m_radius2, std::fabs(radius.value) * (1 + 1e-15));
}

CappedQuadric::Coefficients Cylinder::side(Bounded dd, Bounded da, Bounded wd, Bounded wa, Bounded ww) const {
    Coefficients q;
    const Bounded aa{m_axis2, kUnitRoundoff * m_axis2};
    const Bounded r2{m_radius2Double, 2 * kUnitRoundoff * m_radius2Double};
    coefficients(dd, da, wd, wa, ww, aa, r2, q.a, q.b, q.c);
    return q;
}

CappedQuadric::ExactCoefficients Cylinder::side(const FieldScalar& dd, const FieldScalar& da, const FieldScalar& wd,
                                                const FieldScalar& wa, const FieldScalar& ww) const {
    const exact::Tower& K = *dd.field;
    ExactCoefficients q{dd, dd, dd};
    coefficients(dd, da, wd, wa, ww, FieldScalar{&K, K.constant(m_exactAxis2)}, FieldScalar{&K, K.constant(m_radius2)},
                 q.a, q.b, q.c);
    return q;
}

glm::dvec3 Cylinder::sideNormal(const glm::dvec3& w) const {
    return w - (glm::dot(w, m_axis) / m_axis2) * m_axis;  // the radial direction
}

}  // namespace rt
