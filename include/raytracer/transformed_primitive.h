#pragma once

#include "raytracer/flat_primitive.h"
#include "raytracer/object3d.h"
#include "raytracer/transform_frame.h"

namespace rt {

class Sphere;

// One primitive below a Transform, seen through the frame of every Transform above it
// composed (transform_frame.h): what a Transform flattens into, so that the enclosing group's
// accelerator holds the primitives themselves, each in its world box, rather than one box
// with a structure of its own inside (the same hits, decided the same exact way: the exact
// object-space ray is the world's through the exact composed inverse, as through each
// transform in turn). Hits on it name it; it answers for the primitive in world terms.
class TransformedPrimitive final : public Object3D {
public:
    // frame and primitive.object must outlive it (the Transform that flattened them owns the
    // one, the scene the other); primitive is an entry of a flattening (a primitive, not a
    // group or a transform), its sphere set where it added itself as one.
    TransformedPrimitive(const TransformFrame& frame, const FlatPrimitive& primitive);

    bool intersect(const Ray& r, Hit& h, float tmin) override;
    BoundingBox boundingBox() const override;
    glm::dvec3 normalAt(const Ray& ray, const Hit& hit, float tmin) const override;
    std::optional<exact::Depth> exactDepth(const exact::ExactRay& ray, float tmin) const override;
    std::optional<exact::NormalVector> exactNormal(const exact::ExactRay& ray, const exact::ExactHit& hit,
                                                   float tmin) const override;
    double normalError(const Ray& ray, const Hit& hit, float tmin) const override;
    // The same primitive surface through the same frame: every ray meets both at one t.
    bool hasSameExactSurface(const Object3D& other) const override;
    // (M^-1)^T of a constant normal is constant.
    bool hasConstantNormal() const override { return m_primitive->hasConstantNormal(); }

    const TransformFrame& frame() const { return *m_frame; }
    Object3D& primitive() const { return *m_primitive; }
    // The primitive when it is a sphere, else null.
    const Sphere* sphere() const { return m_sphere; }

private:
    const TransformFrame* m_frame;
    Object3D* m_primitive;
    const Sphere* m_sphere;  // the primitive when it is a sphere: its kernel without a Hit
};

}  // namespace rt
