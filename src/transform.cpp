#include "raytracer/transform.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "raytracer/hit.h"
#include "raytracer/robust.h"

namespace rt {

Transform::Transform(const ExactMatrix& objectToWorld, Object3D* child) : m_child(child) {
    const auto inverse = objectToWorld.inverse();
    if (!inverse) throw std::invalid_argument("the transform's matrix is singular");
    m_toWorld = objectToWorld.rounded();
    m_toObject = inverse->rounded();
    const glm::dmat4 normal = inverse->transposed().rounded();
    m_normalToWorld = glm::dmat3(normal);
}

namespace {

// tmin along the object-space ray, whose t is scale times the world's.
float objectTMin(float tmin, double scale) {
    return tmin == -std::numeric_limits<float>::infinity() ? tmin : static_cast<float>(tmin * scale);
}

}  // namespace

Ray Transform::objectRay(const Ray& r, double& scale) const {
    const glm::dvec3 o(m_toObject * glm::dvec4(r.getOrigin(), 1.0));
    glm::dvec3 d(m_toObject * glm::dvec4(r.getDirection(), 0.0));
    scale = std::sqrt(glm::dot(d, d));
    return Ray(o, d / scale);
}

bool Transform::intersect(const Ray& r, Hit& h, float tmin) {
    double scale = 0;
    const Ray ray = objectRay(r, scale);
    if (!(scale > 0) || !std::isfinite(scale)) return false;
    Hit inside;
    if (!m_child->intersect(ray, inside, objectTMin(tmin, scale))) return false;
    const double t = inside.getT() / scale;
    if (!(t < h.getT())) return false;
    h.set(t, 0.0, inside.getMaterial(), this, r.pointAtParameter(t));
    return true;
}

glm::dvec3 Transform::normalAt(const Ray& r, const Hit&, float tmin) const {
    // The same intersection again, in object space: only the final hit of a ray asks for it.
    double scale = 0;
    const Ray ray = objectRay(r, scale);
    Hit inside;
    if (!m_child->intersect(ray, inside, objectTMin(tmin, scale)) || !inside.getObject()) return glm::dvec3(0.0);
    const glm::dvec3 n = m_normalToWorld * inside.getObject()->normalAt(ray, inside, objectTMin(tmin, scale));
    const double length = std::sqrt(glm::dot(n, n));
    return length > 0 ? n / length : glm::dvec3(0.0);
}

BoundingBox Transform::boundingBox() const {
    const BoundingBox child = m_child->boundingBox();
    if (child.empty()) return child;
    if (child.unbounded()) return BoundingBox::everything();
    BoundingBox box;
    for (int corner = 0; corner < 8; ++corner) {
        const glm::dvec4 p((corner & 1) ? child.max.x : child.min.x, (corner & 2) ? child.max.y : child.min.y,
                           (corner & 4) ? child.max.z : child.min.z, 1.0);
        const glm::dvec3 q(m_toWorld * p);
        for (int i = 0; i < 3; ++i) {
            box.min[i] = std::min(box.min[i], q[i]);
            box.max[i] = std::max(box.max[i], q[i]);
        }
    }
    // The rounded matrix and products: widen generously, relative to the box's extent.
    const glm::dvec3 extent = box.max - box.min;
    const double pad = 1e-9 * (std::fabs(box.max.x) + std::fabs(box.max.y) + std::fabs(box.max.z) +
                               std::fabs(box.min.x) + std::fabs(box.min.y) + std::fabs(box.min.z) +
                               extent.x + extent.y + extent.z) + 1e-300;
    box.min -= glm::dvec3(pad);
    box.max += glm::dvec3(pad);
    return box;
}

}  // namespace rt
