#pragma once

#include <optional>

#include "raytracer/object3d.h"
#include "raytracer/robust.h"
#include "raytracer/scene_number.h"

namespace rt {

class Sphere final : public Object3D {
public:
    Sphere(const SceneVec3& center, const SceneNumber& radius, const Material* material);
    Sphere(const glm::dvec3& center, double radius, const Material* material)
        : Sphere(SceneVec3(center.x, center.y, center.z), SceneNumber(radius), material) {}

    bool intersect(const Ray& r, Hit& h, float tmin) override;
    BoundingBox boundingBox() const override;
    std::optional<exact::Depth> exactDepth(const exact::ExactRay& ray,
                                           float tmin) const override;

    // The ray parameter of the nearest intersection at t >= tmin, with its error bound
    // (exact method) or 0, without touching any Hit: what Group uses.
    std::optional<Bounded> nearestT(const Ray& r, float tmin) const;

    const glm::dvec3& getCenter() const { return m_center; }
    double getRadius() const { return m_radius; }

private:
    glm::dvec3 m_center;
    double m_radius;
    SceneVec3 m_exactCenter;
    SceneNumber m_exactRadius;
};

}  // namespace rt
