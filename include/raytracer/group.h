#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include "raytracer/object3d.h"

namespace rt {

class Sphere;

// A list of objects; a ray hits the nearest of them (among equal ones, the earliest in
// depth-first order). Groups nest. The first intersect() flattens every primitive below the
// group and builds an acceleration structure over them (a BVH, or for parallel rays a grid
// in their plane), so a ray only tests what it can reach; objects cannot be added after that.
class Group final : public Object3D {
public:
    explicit Group(int numObjects);
    ~Group() override;

    // Puts object in slot index (0 <= index < numObjects); the caller keeps ownership.
    void addObject(int index, Object3D* object);
    // Same, the group owns the object.
    void addObject(int index, std::unique_ptr<Object3D> object);
    // Puts each of objects (a range of objects, not pointers) in slots first, first + 1, ...:
    // addObject for each, checked and grown once for all (a run's million spheres).
    template <typename Objects>
    void addObjects(int first, Objects& objects) {
        Object3D** slot = slotsFrom(first, objects.size());
        for (auto& object : objects) {
            if (!*slot) ++m_filled;
            *slot++ = &object;
        }
    }

    int getNumObjects() const { return m_numObjects; }
    int getNumFilled() const { return m_filled; }
    // (Not while another thread builds the group: its slots may move into the flat list.)
    Object3D* getObject(int index) const;

    bool intersect(const Ray& r, Hit& h, float tmin) override;
    // intersect for n rays of one context at once (a camera tile); changed[k] is what
    // intersect(*rays[k], hits[k], tmin) returns, and hits[k] what it leaves.
    void intersectPacket(const Ray* const* rays, Hit* hits, bool* changed, int n, float tmin);
    BoundingBox boundingBox() const override;
    glm::dvec3 normalAt(const Ray& ray, const Hit& hit, float tmin) const override;
    std::optional<exact::Depth> exactDepth(const exact::ExactRay& ray,
                                           float tmin) const override;
    // A group flattens into its children: it is frozen from then on.
    void appendPrimitives(Flattening& into) override;
    // Whether every child shows none (back_faces.h).
    bool showsNoBackFaces(const Viewpoint& viewpoint) const override;

    // Flattens the primitives below the group now rather than at the first intersect().
    void build();
    // Builds now the acceleration structure rays of this context will use (the image-plane
    // grid for parallel rays, else the BVH), rather than at the first such ray.
    void prepare(const RayContext& context);
    // The depth origin the hits of this context's rays are measured from (depth_origin.h),
    // once prepare() built its plane grid; null if there is none.
    const DepthOrigin* depthOrigin(const RayContext& context) const;

    // The acceleration structure, defined in group.cpp.
    struct Accel;

private:
    // Slots first to first + count - 1, checked as addObject checks one, the first of them.
    Object3D** slotsFrom(int first, size_t count);
    void buildOnce();
    // Everything but a ray of the plane grid's context: builds what that needs first.
    bool intersectOther(const Ray& r, Hit& h, float tmin);

    int m_numObjects;
    std::vector<Object3D*> m_objects;  // grows as slots are filled: the count may be untrusted
    // Once built, where the flat list holds exactly the slots' objects, slot for slot (a
    // group of primitives alone, no slot empty: a scene of a million spheres), m_objects is
    // freed and the slots are read from there: 8 MB less for a million.
    bool m_slotsInFlatList = false;
    size_t slotCount() const;
    Object3D* slot(size_t index) const;
    std::vector<std::unique_ptr<Object3D>> m_owned;
    int m_filled = 0;
    // Built at most once, by whichever thread gets here first. (Not std::call_once: in
    // libstdc++ it costs tens of nanoseconds even after the first call, on every ray.)
    std::atomic<bool> m_built{false};
    // Set when this group was flattened into an enclosing group's structure.
    mutable std::atomic<bool> m_frozen{false};
    std::mutex m_buildMutex;
    std::unique_ptr<Accel> m_accel;
    // m_accel once its plane grid is built: the one load a ray of that grid's context needs.
    std::atomic<const Accel*> m_planeReady{nullptr};
};

}  // namespace rt
