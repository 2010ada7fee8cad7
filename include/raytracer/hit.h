#pragma once

#include <cstring>
#include <limits>
#include <glm/vec3.hpp>

#include "raytracer/robust.h"

namespace rt {

class DepthOrigin;
class Material;
class Object3D;

// The nearest intersection found so far along a ray. t starts at +infinity (no hit).
class Hit {
public:
    Hit() = default;

    double getT() const { return m_t; }
    // |t - exact t| <= tError (0 for every method but the exact one)
    double getTError() const { return m_tError; }
    const Material* getMaterial() const { return m_material; }
    const Object3D* getObject() const { return m_object; }
    const glm::dvec3& getIntersectionPoint() const { return m_point; }
    // The unit surface normal at the hit, facing as the primitive defines it (outward for a
    // sphere, the normal as given for a plane, counter-clockwise for a triangle); set for the
    // final hit only (Object3D::normalAt), since most hits found along a ray are replaced.
    const glm::dvec3& getNormal() const { return m_normal; }
    void setNormal(const glm::dvec3& normal) { m_normal = normal; }
    bool hasHit() const { return m_object != nullptr; }
    // t as origin + offset (origin null: t itself), for decisions that must not lose the
    // offset's precision to the magnitude of t (depth_origin.h).
    const DepthOrigin* getDepthOrigin() const { return m_origin; }
    Bounded getDepthOffset() const {
        if (!m_origin) return Bounded{m_t, m_tError};
        Bounded offset;
        std::memcpy(&offset.value, m_offsetBytes, sizeof(double));
        std::memcpy(&offset.error, m_offsetBytes + sizeof(double), sizeof(double));
        return offset;
    }

    void set(double t, double tError, const Material* material, const Object3D* object,
             const glm::dvec3& point) {
        m_t = t;
        m_tError = tError;
        m_material = material;
        m_object = object;
        m_point = point;
        m_origin = nullptr;
    }
    // A hit at t = origin + offset, t worked out by the caller (origin->total(offset)).
    void setFromOrigin(const DepthOrigin* origin, Bounded offset, Bounded t, const Material* material,
                       const Object3D* object, const glm::dvec3& point) {
        set(t.value, t.error, material, object, point);
        m_origin = origin;
        std::memcpy(m_offsetBytes, &offset.value, sizeof(double));
        std::memcpy(m_offsetBytes + sizeof(double), &offset.error, sizeof(double));
    }

private:
    double m_t = std::numeric_limits<double>::infinity();
    double m_tError = 0.0;
    const Material* m_material = nullptr;
    const Object3D* m_object = nullptr;
    glm::dvec3 m_point{0.0};
    glm::dvec3 m_normal{0.0};
    const DepthOrigin* m_origin = nullptr;
    // The offset (value, error), with an origin only: else t itself is the offset. Raw bytes
    // left uninitialised: every ray constructs a Hit, and two more initialised doubles cost
    // it about ten instructions (measured); bytes may be copied uninitialised, doubles not.
    alignas(double) unsigned char m_offsetBytes[2 * sizeof(double)];
};

}  // namespace rt
