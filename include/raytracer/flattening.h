#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "raytracer/flat_primitive.h"

namespace rt {

// A group's flattening, as it goes: the primitives found so far, depth first, and the lists of
// objects still to visit. Each object says what it is by what it adds (Object3D::
// appendPrimitives): a primitive adds itself, a sphere itself as a sphere (whose kernel the
// accelerators call without a virtual call), a group its children. Lists are kept on an
// explicit stack, so that nesting depth costs no call stack.
class Flattening {
public:
    void addPrimitive(Object3D& object) { add(object, false); }
    void addSphere(Sphere& sphere);  // (in sphere.cpp, where a Sphere is an Object3D)
    // Visits objects (null slots skipped) before whatever was pending; objects is referred to,
    // not copied, and must outlive the walk (a group's own list does).
    void expand(const std::vector<Object3D*>& objects) {
        // The first list is the group's own: at least that many primitives, each 16 bytes (a
        // million spheres' list grown by doubling would reach 17 MB, and 25 MB while it moves).
        if (m_pending.empty() && m_primitives.empty()) m_primitives.reserve(objects.size());
        m_pending.emplace_back(&objects, 0);
    }

    // The next object to visit, or null when there is none.
    Object3D* next() {
        while (!m_pending.empty()) {
            auto& [objects, index] = m_pending.back();
            if (index == objects->size()) {
                m_pending.pop_back();
                continue;
            }
            if (Object3D* object = (*objects)[index++]) return object;
        }
        return nullptr;
    }

    std::vector<FlatPrimitive>& primitives() { return m_primitives; }

private:
    void add(Object3D& object, bool isSphere) {
        m_primitives.push_back({&object, static_cast<uint32_t>(m_primitives.size()), isSphere});
    }

    std::vector<FlatPrimitive> m_primitives;
    std::vector<std::pair<const std::vector<Object3D*>*, size_t>> m_pending;
};

}  // namespace rt
