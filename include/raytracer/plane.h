#pragma once

#include "raytracer/exact.h"
#include "raytracer/exact_normal.h"
#include "raytracer/object3d.h"
#include "raytracer/robust.h"
#include "raytracer/scene_number.h"

namespace rt {

// The infinite plane P . n / |n| = offset: the normal is normalised, so offset is the signed
// distance from the origin (COURSE.md section 9, rule 4). A ray parallel to it misses, even
// one that lies in it (rule 3). Seen from either side; its normal is n / |n| on both.
class Plane final : public Object3D {
public:
    // Throws std::invalid_argument for a zero normal.
    Plane(const SceneVec3& normal, const SceneNumber& offset, const Material* material);

    bool intersect(const Ray& r, Hit& h, float tmin) override;
    BoundingBox boundingBox() const override { return BoundingBox::everything(); }
    glm::dvec3 normalAt(const Ray&, const Hit&, float) const override { return m_unitNormal; }
    std::optional<exact::Depth> exactDepth(const exact::ExactRay& ray, float tmin) const override;
    std::optional<exact::NormalVector> exactNormal(const exact::ExactRay&, const exact::ExactHit& hit, float) const override {
        return exact::NormalVector{exact::constantVector(hit.field, m_normal)};
    }
    double normalError(const Ray&, const Hit&, float) const override { return m_unitNormalError; }
    bool hasConstantNormal() const override { return true; }

private:
    // The nearest intersection at t >= tmin with its error bound, without touching a Hit.
    std::optional<Bounded> parameter(const Ray& r, float tmin) const;

    glm::dvec3 m_unitNormal;     // n / |n|, rounded
    double m_unitNormalError;    // per component
    double m_offset;             // rounded
    exact::Rational m_normal[3]; // n as written
    exact::Rational m_exactOffset;
    exact::Rational m_normalLength2;  // n . n
};

}  // namespace rt
