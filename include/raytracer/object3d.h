#pragma once

#include <limits>
#include <optional>

#include "raytracer/bounding_box.h"
#include "raytracer/exact_fwd.h"
#include "raytracer/hit.h"
#include "raytracer/ray.h"

namespace rt {

class Flattening;
class Material;
class TransformFrame;

// Where a camera's rays come from, as the object space of an object below transforms sees it:
// what Object3D::showsNoBackFaces is asked with (back_faces.h).
struct Viewpoint {
    // The camera's tmin is minus infinity: every hit is its ray's nearer root, wherever the
    // ray starts (the fields below are then unused).
    bool nearerRootCounts = false;
    // Else the one point every ray starts from (Camera::singleViewpoint).
    glm::dvec3 origin{0.0};  // within originError, per coordinate, of the exact point
    double originError = 0;
    // The object space's map from the world, the frames of the transforms above composed as
    // the flattening composes them; null: the world itself.
    const TransformFrame* frame = nullptr;
    const Ray* worldRay = nullptr;  // one of the camera's rays, which a frame takes into its space
};

// Anything a ray can hit.
class Object3D {
public:
    Object3D() = default;
    explicit Object3D(const Material* material) : m_material(material) {}
    virtual ~Object3D() = default;
    Object3D(const Object3D&) = delete;
    Object3D& operator=(const Object3D&) = delete;

    // Records an intersection at t >= tmin in h if it is strictly nearer than h's (an equal t
    // keeps the earlier object). Returns whether h changed.
    virtual bool intersect(const Ray& r, Hit& h, float tmin) = 0;

    // A box holding every point the object can be hit at, enlarged enough that a box test in
    // floating point never culls a ray that hits the object.
    virtual BoundingBox boundingBox() const = 0;
    // A sphere holding every point the object can be hit at, for accelerators that place
    // primitives by spheres (the plane grid's discs), where the object knows one tighter than
    // its box's (a slanted cylinder's box's sphere has about three times the cross-section of
    // its own); nullopt (the default): the sphere around the box.
    struct BoundingSphere {
        glm::dvec3 centre;
        double radius;
    };
    virtual std::optional<BoundingSphere> boundingSphere() const { return std::nullopt; }

    // The exact ray parameter of this object's intersection with an exactly known ray, for
    // deciding ties and depth bytes that floating point cannot; nullopt if it cannot say (the
    // default). Out of line, so that this header needs exact.h's types by name only.
    virtual std::optional<exact::Depth> exactDepth(const exact::ExactRay& ray, float tmin) const;

    // The unit normal, in the ray's space, at hit (a hit this object recorded on ray with tmin).
    virtual glm::dvec3 normalAt(const Ray& ray, const Hit& hit, float tmin) const = 0;

    // Adds what the object contributes to a group's flat list of primitives: by default itself
    // (Group adds its children; Sphere adds itself as a sphere).
    virtual void appendPrimitives(Flattening& into);

    // Whether every ray meets this object and other at exactly the same t, known without
    // arithmetic (duplicates, however written): such hits tie without exact arithmetic. The
    // default, false, is always safe.
    virtual bool hasSameExactSurface(const Object3D& /*other*/) const { return false; }

    // For exact shading: the normal normalAt gives, facing the same way but not normalised,
    // exactly, at the hit this object has on the exactly known ray (hit: its exactDepth);
    // coordinates in hit.field. nullopt if the object cannot say: then shading decides from
    // normalAt's doubles as they are.
    virtual std::optional<exact::NormalVector> exactNormal(const exact::ExactRay& ray, const exact::ExactHit& hit,
                                                           float tmin) const;
    // A bound on every component of |normalAt(ray, hit, tmin) - the exact unit normal|, for the
    // shading's floating-point filter. Infinity: none known, and then shading decides from
    // normalAt's doubles as they are, without asking exactNormal (an object that has an exact
    // normal gives a bound too). 2 bounds any two unit vectors: it sends every decision that
    // depends on the normal to exact arithmetic (a normal the doubles cannot tell at all).
    virtual double normalError(const Ray& /*ray*/, const Hit& /*hit*/, float /*tmin*/) const {
        return std::numeric_limits<double>::infinity();
    }
    // Whether exactNormal does not depend on the ray (a plane's, a triangle's): shading
    // decisions that depend on nothing else may then be made once for the object.
    virtual bool hasConstantNormal() const { return false; }

    // Whether no exact hit of the camera's rays (from viewpoint) on any primitive below this
    // object is back-facing, each such hit within magnitudes where normalError is finite:
    // back_faces.h says why that lets a render skip the back-face test. Each kind of object
    // answers for itself (a sphere that the viewpoint is certainly outside of; a group or a
    // transform for what is below it); false, the default, where it cannot tell.
    virtual bool showsNoBackFaces(const Viewpoint& /*viewpoint*/) const { return false; }

    const Material* getMaterial() const { return m_material; }

protected:
    const Material* m_material = nullptr;  // owned by the scene
};

}  // namespace rt
