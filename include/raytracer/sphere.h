#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <typeinfo>

#include "raytracer/exact.h"
#include "raytracer/exact_normal.h"
#include "raytracer/flat_primitive.h"
#include "raytracer/object3d.h"
#include "raytracer/robust.h"
#include "raytracer/scene_number.h"

namespace rt {

// The discriminant g = r^2 - |f - (f.d) d|^2 (f = o - c, d a unit direction) and b = f.d of
// the ray/sphere quadratic, with rigorous bounds on their distance from the exact values,
// given how far o and d may be from the exact ray (per component).
struct SphereDiscriminant {
    Bounded g;
    Bounded b;
};
SphereDiscriminant boundedDiscriminant(const glm::dvec3& origin, double originError,
                                       const glm::dvec3& direction, double directionError,
                                       const glm::dvec3& center, double radius);

// The same for a direction d of any length (a Transform's object space): g / (d.d) and
// (f.d) / (d.d), which play the unit direction's g and b (t = -b -+ sqrt(g)).
SphereDiscriminant boundedDiscriminantAnyLength(const glm::dvec3& origin, double originError,
                                                const glm::dvec3& direction, double directionError,
                                                const glm::dvec3& center, double radius);

class Sphere final : public Object3D {
public:
    Sphere(const SceneVec3& center, const SceneNumber& radius, const Material* material);
    // Numbers read plainly (plain_sphere_block.h): each exact value is the shortest decimal of
    // its double, and within the geometry's range, so there is nothing to check about them.
    struct ShortestDecimals {};
    // (Inline: a run makes a million of them.)
    Sphere(const glm::dvec3& center, double radius, const Material* material, ShortestDecimals)
        : Object3D(material), m_center(center), m_radius(radius), m_exact(kExactIsShortestDecimal) {}
    Sphere(const glm::dvec3& center, double radius, const Material* material)
        : Sphere(SceneVec3(center.x, center.y, center.z), SceneNumber(radius), material) {}
    ~Sphere() override;

    bool intersect(const Ray& r, Hit& h, float tmin) override;
    BoundingBox boundingBox() const override;
    glm::dvec3 normalAt(const Ray& ray, const Hit& hit, float tmin) const override;
    // p - c at the exact hit point.
    std::optional<exact::NormalVector> exactNormal(const exact::ExactRay& ray, const exact::ExactHit& hit,
                                           float tmin) const override;
    double normalError(const Ray& ray, const Hit& hit, float tmin) const override;
    std::optional<exact::Depth> exactDepth(const exact::ExactRay& ray,
                                           float tmin) const override;

    // The ray parameter of the nearest intersection at t >= tmin, with its error bound
    // (exact method) or 0, without touching any Hit: what Group uses.
    std::optional<Bounded> nearestT(const Ray& r, float tmin) const;

    void appendPrimitives(Flattening& into) override;
    // None where the nearer root counts or the viewpoint is certainly outside it (back_faces.h).
    bool showsNoBackFaces(const Viewpoint& viewpoint) const override;
    // Another sphere with the same exact geometry (a final class: the type test is exact).
    bool hasSameExactSurface(const Object3D& other) const override {
        return typeid(other) == typeid(Sphere) && hasSameExactGeometry(static_cast<const Sphere&>(other));
    }

    // Exactly the same centre and radius, however written (then every ray meets both at the
    // same t): canonical values (scene_number.h) make this a comparison of representations,
    // and different doubles mean different values.
    bool hasSameExactGeometry(const Sphere& o) const {
        return m_radius == o.m_radius && hasSameExactCenter(o) && sameExact(o, 3);
    }
    bool hasSameExactCenter(const Sphere& o) const {
        return m_center == o.m_center && sameExact(o, 0) && sameExact(o, 1) && sameExact(o, 2);
    }

    // sign(radius - o's radius), exactly.
    int compareExactRadius(const Sphere& o) const;

    const glm::dvec3& getCenter() const { return m_center; }
    double getRadius() const { return m_radius; }
    // The centre and radius as written.
    SceneVec3 exactCenter() const { return SceneVec3(exactNumber(0), exactNumber(1), exactNumber(2)); }
    SceneNumber exactRadius() const { return exactNumber(3); }

    // The sphere in one plane frame, exactly: its centre's plane coordinates (pu, pv) and
    // depth pz (each an element of the ray's field) and r^2. A sphere on a silhouette needs
    // them at every pixel there; worked out once, they make an exact fallback about half as
    // costly. The first frame asked about is kept; for any other, holder keeps them.
    struct ExactInFrame {
        uint64_t frameId;
        exact::Number pu, pv, pz;
        exact::Rational r2;
    };
    const ExactInFrame& inFrame(const exact::ExactRay& ray, std::unique_ptr<ExactInFrame>& holder) const;

private:
    std::unique_ptr<ExactInFrame> exactInFrame(const exact::ExactRay& ray) const;

    // Coordinate i of the centre (0 to 2) or the radius (3), as written.
    SceneNumber exactNumber(int i) const;
    double valueOf(int i) const { return i < 3 ? m_center[i] : m_radius; }
    // Whether number i has the same exact value in both (their doubles being equal).
    bool sameExact(const Sphere& o, int i) const {
        const uintptr_t kind = exactKind();
        if (kind == o.exactKind() && kind != kExactIsOwned) return true;
        return exactNumber(i).exact == o.exactNumber(i).exact;
    }

    glm::dvec3 m_center;
    double m_radius;
    // Where the exact values of centre and radius come from, rather than 96 bytes of them in
    // every sphere (a million spheres are read from files of short decimals): each is the
    // exact value of its double (spheres made from doubles), or each is the shortest decimal
    // that rounds to its double (every number of at most 15 significant digits: scene files),
    // or else they are kept in an owned ExactGeometry. With them, the ExactInFrame of the first
    // frame asked about (owned; set once, then read by any thread).
    struct ExactGeometry {
        SceneNumber numbers[4];
        mutable std::atomic<const ExactInFrame*> inFrame{nullptr};
    };
    // Both in one word, a sphere's last (it is 56 bytes, not 64): the kind of exact values in
    // its two lowest bits, which are zero in any pointer from new (aligned to 16); above them the
    // ExactInFrame for the first two kinds (zero: none yet), the ExactGeometry for the third.
    static constexpr uintptr_t kExactIsDouble = 0, kExactIsShortestDecimal = 1, kExactIsOwned = 2, kKindBits = 3;
    uintptr_t exactKind() const { return m_exact.load(std::memory_order_relaxed) & kKindBits; }
    const ExactGeometry* ownedGeometry() const {
        return reinterpret_cast<const ExactGeometry*>(m_exact.load(std::memory_order_relaxed) & ~kKindBits);
    }
    const ExactInFrame* keptInFrame() const;
    // Keeps frame as the first frame's, unless one already is: false then (frame is not kept).
    bool keepInFrame(const ExactInFrame* frame) const;
    mutable std::atomic<uintptr_t> m_exact{kExactIsDouble};
};

inline const Sphere* FlatPrimitive::sphere() const {
    return isSphere ? static_cast<const Sphere*>(object) : nullptr;
}

}  // namespace rt
