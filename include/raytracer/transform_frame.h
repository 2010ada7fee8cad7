#pragma once

#include <cmath>
#include <optional>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "raytracer/bounding_box.h"
#include "raytracer/exact.h"
#include "raytracer/matrix.h"
#include "raytracer/object3d.h"

namespace rt {

// Whether every coordinate is finite: a ray whose origin or direction is not, once moved into
// an object space, misses (and a box that is not falls back to a coarser one).
inline bool isFinite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The map between an object space and the world, M (object to world), as rays, boxes and
// normals cross it: what a Transform sees its child through, and what each primitive it
// flattens into (transformed_primitive.h) sees its primitive through. A ray is taken into
// object space with M^-1 (origin as a point, direction as a vector, not normalised), so the
// object's t is the world's t (COURSE.md section 5); the normal comes back through the
// inverse transpose, normalised. The ray in object space carries bounds on its rounding and
// an exact counterpart (the world's exact ray through the exact M^-1), so the object decides
// hit or miss, nearest hit and ties exactly, as it does outside a transform.
class TransformFrame {
public:
    // Throws std::invalid_argument for a singular matrix.
    explicit TransformFrame(const ExactMatrix& objectToWorld);
    // inner's object space seen from outer's world: M = M_outer M_inner, composed exactly
    // (and its inverse M_inner^-1 M_outer^-1), rounded once.
    TransformFrame(const TransformFrame& outer, const TransformFrame& inner);

    // What a ray in object space carries beside its doubles: the bounds of their rounding and
    // who rebuilds it exactly (from the world ray's own source). Lives on the caller's stack.
    struct ObjectSpace final : exact::RaySource {
        const TransformFrame* frame = nullptr;
        const exact::RaySource* world = nullptr;
        RayContext context;
        exact::ExactRay exactRay(const ScreenSample& sample) const override;
    };
    // The ray in object space; space receives its context (the ray points to it).
    Ray objectRay(const Ray& r, ObjectSpace& space) const;
    // The exactly known world ray in object space: M^-1 o, M^-1 d (not normalised).
    exact::ExactRay toObject(const exact::ExactRay& world) const;

    // A world box holding the object box's image (widened past the rounding of M).
    BoundingBox worldBox(const BoundingBox& objectBox) const;
    // A world box holding the image of the sphere (an ellipsoid): centre M c, half-width
    // r |row i of M's 3x3| along axis i, widened as worldBox.
    BoundingBox worldBoxOfSphere(const glm::dvec3& center, double radius) const;
    // A ball holding the exact image of the sphere (its exact centre and radius, the decimals
    // its doubles were rounded from), centred at the double ballCenter exactly, of radius
    // ballRadius: for a filter that passes the rays certainly missing it (the packet walk's
    // SphereMissFilter). False where the doubles overflow.
    bool enclosingBallOfSphere(const glm::dvec3& center, double radius, glm::dvec3& ballCenter,
                               double& ballRadius) const;

    // Object3D's questions about an object seen through the frame, child being the object in
    // object space and self the object the world's hits name (transform.h says what each
    // answers). intersect records the child's hit in h (world t), as self.
    bool intersect(Object3D& child, const Object3D& self, const Ray& r, Hit& h, float tmin) const;
    // The unit world normal at the child's hit on the object-space ray.
    glm::dvec3 normalAt(Object3D& child, const Object3D& self, const Ray& r, const Hit& hit, float tmin) const;
    double normalError(Object3D& child, const Object3D& self, const Ray& r, const Hit& hit, float tmin) const;
    // (M^-1)^T n, exactly, with n primitive's exact normal at its hit on the exact object-space
    // ray (primitive: what the world's hit found in object space).
    std::optional<exact::NormalVector> exactNormal(const Object3D& primitive, const exact::ExactRay& objectRay,
                                                   const exact::ExactHit& worldHit, float tmin) const;

    const glm::dmat4& toWorld() const { return m_toWorld; }
    // Whether M^-1's row sums A and M's stretch S (an upper bound on its largest singular
    // value) are moderate, A S <= 1024 and each <= 2^40: then a unit world direction within
    // 2^-30 of the exact one maps to an object-space d whose bounds stay finite (the sphere
    // test's |d|^2 is at least 1 / (2 S^2), far above its error bound), as back_faces.cpp needs.
    bool wellConditioned() const;

private:
    // Everything but the exact matrices, from them.
    void derive();
    // A bound on the error of coordinate i of the rounded M p, for |p| <= absPoint (per axis).
    double imageError(int i, const glm::dvec3& absPoint) const;

    ExactMatrix m_exactToWorld;
    ExactMatrix m_exactToObject;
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
    // An upper bound on the largest singular value of the exact M's 3x3 (how far it stretches a
    // unit vector), for enclosingBallOfSphere.
    double m_largestStretch = 0;
};

}  // namespace rt
