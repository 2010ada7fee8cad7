#include "raytracer/cone.h"

#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace rt {

Cone::Cone(const SceneVec3& base, const SceneVec3& apex, const SceneNumber& radius, const Material* material)
    : CappedQuadric(base, apex, material) {
    if (m_exactAxis2 == 0) throw std::invalid_argument("cone base and apex must differ");
    const exact::Rational r = exact::toRational(radius);
    if (r <= 0) throw std::invalid_argument("cone radius must be positive");
    m_radius2 = r * r;
    m_radius2Double = m_radius2.get_d();
    setCaps(m_radius2, exact::Rational(-1), std::fabs(radius.value) * (1 + 1e-15));
}

CappedQuadric::Coefficients Cone::side(Bounded dd, Bounded da, Bounded wd, Bounded wa, Bounded ww) const {
    Coefficients q;
    const Bounded aa{m_axis2, kUnitRoundoff * m_axis2};
    const Bounded r2{m_radius2Double, 2 * kUnitRoundoff * m_radius2Double};
    coefficients(dd, da, wd, wa, ww, aa, r2, q.a, q.b, q.c);
    return q;
}

CappedQuadric::ExactCoefficients Cone::side(const FieldScalar& dd, const FieldScalar& da, const FieldScalar& wd,
                                            const FieldScalar& wa, const FieldScalar& ww) const {
    const exact::Tower& K = *dd.field;
    ExactCoefficients q{dd, dd, dd};
    coefficients(dd, da, wd, wa, ww, FieldScalar{&K, K.constant(m_exactAxis2)}, FieldScalar{&K, K.constant(m_radius2)},
                 q.a, q.b, q.c);
    return q;
}

// The gradient of a.a (|w|^2 a.a - (w.a)^2) - r^2 (a.a - w.a)^2, which points outward.
glm::dvec3 Cone::sideNormal(const glm::dvec3& w) const {
    const double wa = glm::dot(w, m_axis);
    return m_axis2 * (2 * m_axis2 * w - 2 * wa * m_axis) + 2 * m_radius2Double * (m_axis2 - wa) * m_axis;
}

}  // namespace rt
