#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "raytracer/depth_order.h"
#include "raytracer/depth_origin.h"
#include "raytracer/flat_primitive.h"
#include "raytracer/sphere.h"

namespace rt {

// The nearest hit along one ray among a group's flat primitives, as an accelerator offers them.
// The hit it starts from counts as earlier than all of them, so it is only ever replaced by a
// strictly nearer one: it can be updated in place. With a depth origin (depth_origin.h), the
// depths it is given and keeps are offsets from it.
class NearestHit {
public:
    NearestHit(const std::vector<FlatPrimitive>& primitives, const Ray& ray, Hit& best, float tmin,
               const DepthOrigin* origin = nullptr)
        : m_primitives(primitives.data()), m_ray(ray), m_best(best), m_tmin(tmin), m_origin(origin) {
        // A hit from elsewhere is re-expressed from this origin (its t and bound unchanged).
        if (best.hasHit() && best.getDepthOrigin() != origin) [[unlikely]] {
            const Bounded whole{best.getT(), best.getTError()};
            best.setFromOrigin(origin, fromThisOrigin(whole), whole, best.getMaterial(), best.getObject(),
                               best.getIntersectionPoint());
        }
    }

    const Ray& ray() const { return m_ray; }
    float tmin() const { return m_tmin; }
    const Hit& best() const { return m_best; }
    bool changed() const { return m_changed; }
    // No hit farther than this (as an offset from the origin) can replace the best one.
    double limit() const { return m_best.getDepthOffset().value + m_best.getDepthOffset().error; }

    // Keeps a hit at t on prim if it is nearer than the best (or as near and earlier).
    void keep(Bounded t, const FlatPrimitive& prim, const Material* material) {
        const int s = m_best.hasHit() ? compareDepths(m_ray, m_origin, t, *prim.object, m_best, m_tmin) : -1;
        if (s < 0 || (s == 0 && static_cast<int64_t>(prim.order) < m_bestOrder)) {
            if (m_origin) {
                const Bounded whole = m_origin->total(t);
                m_best.setFromOrigin(m_origin, t, whole, material, prim.object, m_ray.pointAtParameter(whole.value));
            } else {
                m_best.set(t.value, t.error, material, prim.object, m_ray.pointAtParameter(t.value));
            }
            m_bestOrder = prim.order;
            m_changed = true;
        }
    }

    // Tests primitive i with its own intersection code and keeps what it finds.
    void consider(uint32_t i) { consider(m_primitives[i]); }
    // The same for a copy of one of the list's entries (an accelerator's, in its own order).
    void consider(const FlatPrimitive& prim) {
        std::optional<Bounded> t;
        const Material* material = prim.object->getMaterial();
        if (prim.sphere()) {
            t = prim.sphere()->nearestT(m_ray, m_tmin);
        } else {
            Hit own;
            if (prim.object->intersect(m_ray, own, m_tmin)) {
                t = Bounded{own.getT(), own.getTError()};
                material = own.getMaterial();
            }
        }
        if (t) keep(fromThisOrigin(*t), prim, material);
    }

    // Whether the ray, exactly, meets the sphere (for tmin = -infinity, the plane kernel's).
    // (The exact ray is not kept for the next such test of this ray: a member of its size
    // would cost every ray, and a second undecided sphere along one ray is rare.)
    [[gnu::noinline]] bool exactlyMeets(const Sphere& sphere) const {
        return sphere.exactDepth(m_ray.context().exactSource->exactRay(m_ray.sample()), m_tmin).has_value();
    }

private:
    // A whole t as an offset from the origin.
    Bounded fromThisOrigin(Bounded t) const { return m_origin ? t - m_origin->approx() : t; }

    const FlatPrimitive* m_primitives;  // the list's data: one load less per primitive considered
    const Ray& m_ray;
    Hit& m_best;
    float m_tmin;
    const DepthOrigin* m_origin;
    int64_t m_bestOrder = -1;
    bool m_changed = false;
};

}  // namespace rt
