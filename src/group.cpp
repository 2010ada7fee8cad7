#include "raytracer/group.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <numeric>

#include <glm/geometric.hpp>

#include "raytracer/back_faces.h"
#include "raytracer/bvh.h"
#include "raytracer/flattening.h"
#include "raytracer/image_plane_grid.h"
#include "raytracer/release_memory.h"
#include "raytracer/scene_grammar.h"

namespace rt {

// What a group builds over the primitives below it: their flat list, and the accelerators
// (accelerator.h) over it, each built when first needed (an orthographic render never needs
// the BVH), under buildMutex.
struct Group::Accel {
    FlatPrimitives primitives;
    std::atomic<bool> bvhBuilt{false};
    std::unique_ptr<Bvh> bvh;
    // For the first parallel context seen; rays find it through Group::m_planeReady.
    std::unique_ptr<ImagePlaneGrid> grid;
    std::mutex buildMutex;
};

Group::Group(int numObjects) : m_numObjects(numObjects) {
    if (numObjects < 0) throw std::invalid_argument("a group cannot have a negative size");
}

bool Group::showsNoBackFaces(const Viewpoint& viewpoint) const {
    return allShowNoBackFaces(slotCount(), [this](size_t i) -> const Object3D* { return slot(i); }, viewpoint);
}

Object3D* Group::getObject(int index) const {
    if (index < 0 || static_cast<size_t>(index) >= slotCount()) return nullptr;
    return slot(static_cast<size_t>(index));
}

size_t Group::slotCount() const { return m_slotsInFlatList ? m_accel->primitives.list.size() : m_objects.size(); }

Object3D* Group::slot(size_t index) const {
    return m_slotsInFlatList ? m_accel->primitives.list[index].object : m_objects[index];
}

Group::~Group() = default;

void Group::addObject(int index, Object3D* object) {
    if (m_accel || m_frozen.load())
        throw std::logic_error("cannot add objects to a group after it was intersected");
    if (index < 0 || index >= getNumObjects())
        throw std::out_of_range("group index " + std::to_string(index) + " out of range");
    if (!object) throw std::invalid_argument("cannot add a null object to a group");
    if (static_cast<size_t>(index) >= m_objects.size())
        m_objects.resize(std::min(std::max(static_cast<size_t>(index) + 1, m_objects.size() * 2), static_cast<size_t>(m_numObjects)), nullptr);
    if (!m_objects[static_cast<size_t>(index)]) ++m_filled;
    m_objects[static_cast<size_t>(index)] = object;
}

Object3D** Group::slotsFrom(int first, size_t count) {
    if (m_accel || m_frozen.load())
        throw std::logic_error("cannot add objects to a group after it was intersected");
    if (first < 0 || count > static_cast<size_t>(getNumObjects() - first))
        throw std::out_of_range(std::to_string(count) + " objects from group index " + std::to_string(first) +
                                " out of range");
    const size_t end = static_cast<size_t>(first) + count;
    if (end > m_objects.size()) m_objects.resize(end, nullptr);
    return m_objects.data() + first;
}

void Group::addObject(int index, std::unique_ptr<Object3D> object) {
    addObject(index, object.get());
    m_owned.push_back(std::move(object));
}

void Group::build() {
    if (m_built.load(std::memory_order_acquire)) return;
    std::lock_guard lock(m_buildMutex);
    if (!m_accel) buildOnce();
    m_built.store(true, std::memory_order_release);
}

void Group::buildOnce() {
    auto accel = std::make_unique<Accel>();
    // Depth-first flattening: each object adds itself, or its children (appendPrimitives).
    Flattening flattening;
    flattening.expand(m_objects);
    while (Object3D* object = flattening.next()) object->appendPrimitives(flattening);
    FlatPrimitives& flat = accel->primitives;
    flat.list = std::move(flattening.primitives());
    for (uint32_t i = 0; i < flat.list.size(); ++i) {
        const BoundingBox box = flat.list[i].object->boundingBox();
        if (box.unbounded())
            flat.unbounded.push_back(i);
        else
            flat.bounds.extend(box);
    }
    const bool slotsInFlatList =
        flat.list.size() == m_objects.size() &&
        std::equal(m_objects.begin(), m_objects.end(), flat.list.begin(),
                   [](const Object3D* object, const FlatPrimitive& prim) { return object == prim.object; });
    m_accel = std::move(accel);
    if (slotsInFlatList) {
        m_slotsInFlatList = true;
        releaseMemory(m_objects);
    }
}

void Group::prepare(const RayContext& context) {
    build();
    Accel& accel = *m_accel;
    std::lock_guard lock(accel.buildMutex);
    if (context.parallel && !accel.grid) {
        accel.grid = std::make_unique<ImagePlaneGrid>(accel.primitives, context);
        m_planeReady.store(&accel, std::memory_order_release);
    } else if (!context.parallel && !accel.bvhBuilt.load(std::memory_order_relaxed)) {
        accel.bvh = std::make_unique<Bvh>(accel.primitives);
        accel.bvhBuilt.store(true, std::memory_order_release);
    }
}

bool Group::intersect(const Ray& r, Hit& h, float tmin) {
    // The common case first: a ray of the context the plane grid was built for, within the
    // view (a screen point outside (0,0)..(1,1) goes through the BVH).
    if (const Accel* accel = m_planeReady.load(std::memory_order_acquire)) {
        const ImagePlaneGrid& grid = *accel->grid;
        if (grid.accepts(r, tmin)) [[likely]] return grid.intersect(r, h, tmin);
    }
    return intersectOther(r, h, tmin);
}

bool Group::intersectOther(const Ray& r, Hit& h, float tmin) {
    build();
    const Accel& accel = *m_accel;
    if (accel.primitives.list.empty()) return false;
    const RayContext& ctx = r.context();
    if (ctx.parallel && !m_planeReady.load(std::memory_order_acquire)) {
        prepare(ctx);  // the grid, for this and the next rays of this context
        return intersect(r, h, tmin);
    }
    if (!accel.bvhBuilt.load(std::memory_order_acquire)) prepare(RayContext{});
    return accel.bvh->intersect(r, h, tmin);
}

void Group::intersectPacket(const Ray* const* rays, Hit* hits, bool* changed, int n, float tmin) {
    if (n <= 0) return;
    build();
    const Accel& accel = *m_accel;
    if (rays[0]->context().parallel || accel.primitives.list.empty()) {
        for (int k = 0; k < n; ++k) changed[k] = intersect(*rays[k], hits[k], tmin);
        return;
    }
    if (!accel.bvhBuilt.load(std::memory_order_acquire)) prepare(RayContext{});
    accel.bvh->intersectPacket(rays, hits, changed, n, tmin);
}

const DepthOrigin* Group::depthOrigin(const RayContext& context) const {
    const Accel* accel = m_planeReady.load(std::memory_order_acquire);
    if (!accel || accel->grid->grid().contextId != context.id) return nullptr;
    return accel->grid->depthOrigin();
}

BoundingBox Group::boundingBox() const {
    BoundingBox box;
    for (size_t i = 0; i < slotCount(); ++i)
        if (const Object3D* child = slot(i)) box.extend(child->boundingBox());
    return box;
}

glm::dvec3 Group::normalAt(const Ray&, const Hit&, float) const {
    // A hit always names the primitive it was found on, never a group.
    return glm::dvec3(0.0);
}

void Group::appendPrimitives(Flattening& into) {
    m_frozen.store(true);  // its objects are now part of the enclosing group's
    if (m_slotsInFlatList) {  // (built on its own before: its slots back in their list)
        for (const FlatPrimitive& prim : m_accel->primitives.list) m_objects.push_back(prim.object);
        m_slotsInFlatList = false;
    }
    into.expand(m_objects);
}

std::optional<exact::Depth> Group::exactDepth(const exact::ExactRay&, float) const {
    // A hit always names the primitive it was found on, never a group.
    return std::nullopt;
}

// The scene grammar's rule (scene_grammar.h): the parser owns a group's structure (counts,
// MaterialIndex, nesting), since a group holds objects of every rule.
namespace {

Object3D& parseNestedGroup(SceneParser& in, int depth) { return in.parseGroup(depth + 1); }

}  // namespace

namespace rules {
extern const ObjectRule group{"Group", "group := Group { numObjects C ( MaterialIndex C | object )* }",
                              parseNestedGroup};
}  // namespace rules

}  // namespace rt
