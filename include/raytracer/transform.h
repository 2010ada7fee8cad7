#pragma once

#include <deque>
#include <mutex>

#include "raytracer/matrix.h"
#include "raytracer/object3d.h"
#include "raytracer/transform_frame.h"
#include "raytracer/transformed_primitive.h"

namespace rt {

// An object seen through the matrix M (object space to world space): transform_frame.h says
// how rays, boxes and normals cross it, and how every decision stays exact. In a group, a
// transform flattens into its primitives, each seen through the composed frames of every
// transform above it (transformed_primitive.h), so that the group's one accelerator holds
// them all; a transform intersected on its own intersects its child through M.
class Transform final : public Object3D {
public:
    // Throws std::invalid_argument for a singular matrix.
    Transform(const ExactMatrix& objectToWorld, Object3D* child);
    ~Transform() override;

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
    // Adds every primitive below the child, in depth-first order, as a TransformedPrimitive
    // seen through the composed frames of this transform and those below it (made once, kept
    // here); the groups below are flattened with it.
    void appendPrimitives(Flattening& into) override;
    // The child's answer in object space: the viewpoint through this frame composed with those
    // above it, for a frame well conditioned enough that the child's bounds stay finite (and
    // false where the nearer root counts: there the shading keeps its normal, as it always has).
    bool showsNoBackFaces(const Viewpoint& viewpoint) const override;

    Object3D* child() const { return m_child; }
    const TransformFrame& frame() const { return m_frame; }

    // The exactly known world ray in object space: M^-1 o, M^-1 d (not normalised).
    exact::ExactRay toObject(const exact::ExactRay& world) const { return m_frame.toObject(world); }

private:
    // The flattened primitives below this transform seen through frame (this one's, or it
    // composed with those above), appended to m_flattened; composed frames go to m_frames.
    void flattenBelow(const TransformFrame& frame, Transform& owner) const;
    // Which of the child's primitives the exact object-space ray meets first (exactDepth's
    // decision), or null.
    const Object3D* nearestPrimitive(const exact::ExactRay& objectRay, float tmin) const;

    Object3D* m_child;  // owned by the scene
    TransformFrame m_frame;
    // What appendPrimitives made, once (the groups that flatten it may build on different
    // threads): the frames composed with those of transforms below, and one
    // TransformedPrimitive per primitive below. (std::call_once's cost per call, which Group
    // avoids on its per-ray path, does not matter here: once per flattening.)
    std::once_flag m_flattenOnce;
    std::deque<TransformFrame> m_frames;
    std::deque<TransformedPrimitive> m_flattened;
};

}  // namespace rt
