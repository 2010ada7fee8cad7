#include "raytracer/depth_order.h"

#include <limits>

namespace rt {

std::optional<Bounded> atOrAfterTMin(const Ray& ray, const Object3D& object, Bounded t, float tmin) {
    if (tmin == -std::numeric_limits<float>::infinity()) return t;
    const int s = certainSignOfDifference(t, exactly(static_cast<double>(tmin)));
    if (s > 0) return t;
    if (s < 0) return std::nullopt;
    const RayContext& ctx = ray.context();
    if (ctx.exactSource && ctx.arithmetic.exact)
        return object.exactDepth(ctx.exactSource->exactRay(ray.sample()), tmin) ? std::optional<Bounded>(t)
                                                                                 : std::nullopt;
    return t.value >= tmin ? std::optional<Bounded>(t) : std::nullopt;
}

bool recordIfNearer(const Ray& ray, Hit& h, const std::optional<Bounded>& t, const Object3D& object,
                    const Material* material, float tmin) {
    if (!t || compareDepths(ray, *t, object, h, tmin) >= 0) return false;
    h.set(t->value, t->error, material, &object, ray.pointAtParameter(t->value));
    return true;
}

}  // namespace rt
