#pragma once

#include <glm/mat4x4.hpp>

#include "raytracer/matrix.h"
#include "raytracer/object3d.h"

namespace rt {

// An object seen through the matrix M (object space to world space). A ray is taken into
// object space with M^-1 (origin as a point, direction as a vector, not normalised), so the
// object's t is the world's t (COURSE.md section 5); the normal comes back through the
// inverse transpose, normalised. The ray in object space carries bounds on its rounding and
// an exact counterpart (the world's exact ray through the exact M^-1), so the child decides
// hit or miss, nearest hit and ties exactly, as it does outside a transform.
class Transform final : public Object3D {
public:
    // Throws std::invalid_argument for a singular matrix.
    Transform(const ExactMatrix& objectToWorld, Object3D* child);

    bool intersect(const Ray& r, Hit& h, float tmin) override;
    BoundingBox boundingBox() const override;
    // Intersects the child again in object space (only the final hit of a ray asks).
    glm::dvec3 normalAt(const Ray& ray, const Hit& hit, float tmin) const override;
    // The child's nearest exact depth along the ray taken exactly into object space.
    std::optional<exact::Depth> exactDepth(const exact::ExactRay& ray, float tmin) const override;
    // (M^-1)^T n, exactly, with n the child's exact normal at its hit on the exact object-space
    // ray; and a bound on normalAt's normal from the child's bound.
    std::optional<exact::NormalVector> exactNormal(const exact::ExactRay& ray, const exact::ExactHit& hit,
                                                   float tmin) const override;
    double normalError(const Ray& ray, const Hit& hit, float tmin) const override;

    Object3D* child() const { return m_child; }

    // The exactly known world ray in object space: M^-1 o, M^-1 d (not normalised).
    exact::ExactRay toObject(const exact::ExactRay& world) const;

private:
    // What a ray in object space carries beside its doubles: the bounds of their rounding and
    // who rebuilds it exactly (from the world ray's own source). Lives on the caller's stack.
    struct ObjectSpace final : exact::RaySource {
        const Transform* transform = nullptr;
        const exact::RaySource* world = nullptr;
        RayContext context;
        exact::ExactRay exactRay(const ScreenSample& sample) const override;
    };
    // The ray in object space; space receives its context (the ray points to it).
    Ray objectRay(const Ray& r, ObjectSpace& space) const;
    // Which of the child's primitives the exact object-space ray meets first (exactDepth's
    // decision), or null.
    const Object3D* nearestPrimitive(const exact::ExactRay& objectRay, float tmin) const;

    Object3D* m_child;  // owned by the scene
    glm::dmat4 m_toWorld;
    glm::dmat4 m_toObject;
    // For the bounds of the object-space ray: of the rounded M^-1, the largest sum of the
    // absolute values of a row's upper three entries, and the largest translation entry.
    double m_maxRowAbsSum = 0;
    double m_maxTranslationAbs = 0;
    glm::dmat3 m_normalToWorld;  // (M^-1)^T, upper 3x3
    // For normalError: the largest sum of the absolute values of a row of m_normalToWorld, and
    // a lower bound on |(M^-1)^T n| over unit vectors n (1 / the Frobenius norm of M's 3x3).
    double m_normalRowAbsSum = 0;
    double m_shortestNormal = 0;
    ExactMatrix m_exactToObject;
};

}  // namespace rt
