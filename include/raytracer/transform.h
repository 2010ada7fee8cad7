#pragma once

#include <glm/mat4x4.hpp>

#include "raytracer/matrix.h"
#include "raytracer/object3d.h"

namespace rt {

// An object seen through the matrix M (object space to world space). A ray is taken into
// object space with M^-1 (origin as a point, direction as a vector, then normalised so the
// object's own intersection code sees a unit direction) and its t scaled back, so a hit's t is
// a world-space t; the normal comes back through the inverse transpose, normalised
// (COURSE.md section 5). Hits inside a transform are decided in double precision, from the
// exact matrix rounded once (exact decisions in transformed space are future work).
class Transform final : public Object3D {
public:
    // Throws std::invalid_argument for a singular matrix.
    Transform(const ExactMatrix& objectToWorld, Object3D* child);

    bool intersect(const Ray& r, Hit& h, float tmin) override;
    BoundingBox boundingBox() const override;
    // Intersects the child again in object space (only the final hit of a ray asks).
    glm::dvec3 normalAt(const Ray& ray, const Hit& hit, float tmin) const override;

    Object3D* child() const { return m_child; }

private:
    // The ray in object space, its direction normalised; scale = |M^-1 d|, t_world = t_obj / scale.
    Ray objectRay(const Ray& r, double& scale) const;

    Object3D* m_child;  // owned by the scene
    glm::dmat4 m_toWorld;
    glm::dmat4 m_toObject;
    glm::dmat3 m_normalToWorld;  // (M^-1)^T, upper 3x3
};

}  // namespace rt
