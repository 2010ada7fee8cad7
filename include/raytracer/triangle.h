#pragma once

#include "raytracer/exact.h"
#include "raytracer/exact_normal.h"
#include "raytracer/object3d.h"
#include "raytracer/robust.h"
#include "raytracer/scene_number.h"

namespace rt {

// The triangle (a, b, c), closed: a ray through an edge or a vertex hits it (COURSE.md
// section 9, rule 2). A ray parallel to its plane misses, and so does every ray if its area is
// zero (rule 3). Its normal is (b - a) x (c - a), normalised: counter-clockwise vertices face
// the viewer.
//
// Hit or miss is decided by the signs of the three edge functions e_k = d . ((p_k - o) x
// (q_k - o)) for the edges (p_k, q_k) = (b, c), (c, a), (a, b): they sum to d . N, and the
// ray meets the closed triangle iff d . N != 0 and no e_k has the opposite sign (Plücker
// coordinates; the same predicate for every triangle sharing an edge, so a mesh is
// watertight). Each sign comes from doubles with an error bound, or exactly when that bound
// cannot settle it.
class Triangle final : public Object3D {
public:
    Triangle(const SceneVec3& a, const SceneVec3& b, const SceneVec3& c, const Material* material);

    bool intersect(const Ray& r, Hit& h, float tmin) override;
    BoundingBox boundingBox() const override;
    glm::dvec3 normalAt(const Ray&, const Hit&, float) const override { return m_unitNormal; }
    std::optional<exact::Depth> exactDepth(const exact::ExactRay& ray, float tmin) const override;
    std::optional<exact::NormalVector> exactNormal(const exact::ExactRay&, const exact::ExactHit& hit, float) const override {
        return exact::NormalVector{exact::constantVector(hit.field, m_exactNormal)};
    }
    double normalError(const Ray&, const Hit&, float) const override { return m_unitNormalError; }
    bool hasConstantNormal() const override { return true; }

    bool degenerate() const { return m_degenerate; }

private:
    std::optional<Bounded> parameter(const Ray& r, float tmin) const;

    glm::dvec3 m_vertex[3];
    exact::Rational m_exactVertex[3][3];
    exact::Rational m_exactNormal[3];  // (b - a) x (c - a), not normalised
    glm::dvec3 m_normal;               // the same, rounded
    double m_normalError;              // per component
    glm::dvec3 m_unitNormal;
    double m_unitNormalError = 0.0;  // per component
    bool m_degenerate;
};

}  // namespace rt
