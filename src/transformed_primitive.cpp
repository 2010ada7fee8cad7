#include "raytracer/transformed_primitive.h"

#include <cmath>
#include <typeinfo>

#include "raytracer/depth_order.h"
#include "raytracer/hit.h"
#include "raytracer/sphere.h"

namespace rt {

TransformedPrimitive::TransformedPrimitive(const TransformFrame& frame, const FlatPrimitive& primitive)
    : Object3D(primitive.object->getMaterial()),
      m_frame(&frame),
      m_primitive(primitive.object),
      m_sphere(primitive.sphere()) {}

bool TransformedPrimitive::intersect(const Ray& r, Hit& h, float tmin) {
    if (!m_sphere) return m_frame->intersect(*m_primitive, *this, r, h, tmin);
    // Sphere::intersect without its Hit: its nearestT, recorded here as the world's hit.
    TransformFrame::ObjectSpace space;
    const Ray ray = m_frame->objectRay(r, space);
    if (!isFinite(ray.getOrigin()) || !isFinite(ray.getDirection())) return false;
    const auto t = m_sphere->nearestT(ray, tmin);
    if (!t) return false;
    return recordIfNearer(r, h, t, *this, m_sphere->getMaterial(), tmin);
}

BoundingBox TransformedPrimitive::boundingBox() const {
    if (m_sphere) return m_frame->worldBoxOfSphere(m_sphere->getCenter(), m_sphere->getRadius());
    return m_frame->worldBox(m_primitive->boundingBox());
}

glm::dvec3 TransformedPrimitive::normalAt(const Ray& r, const Hit& hit, float tmin) const {
    return m_frame->normalAt(*m_primitive, *this, r, hit, tmin);
}

double TransformedPrimitive::normalError(const Ray& r, const Hit& hit, float tmin) const {
    return m_frame->normalError(*m_primitive, *this, r, hit, tmin);
}

std::optional<exact::Depth> TransformedPrimitive::exactDepth(const exact::ExactRay& worldRay, float tmin) const {
    return m_primitive->exactDepth(m_frame->toObject(worldRay), tmin);
}

std::optional<exact::NormalVector> TransformedPrimitive::exactNormal(const exact::ExactRay& worldRay,
                                                                     const exact::ExactHit& hit, float tmin) const {
    return m_frame->exactNormal(*m_primitive, m_frame->toObject(worldRay), hit, tmin);
}

bool TransformedPrimitive::hasSameExactSurface(const Object3D& other) const {
    if (typeid(other) != typeid(TransformedPrimitive)) return false;
    const auto& o = static_cast<const TransformedPrimitive&>(other);
    return m_frame == o.m_frame && m_primitive->hasSameExactSurface(*o.m_primitive);
}

}  // namespace rt
