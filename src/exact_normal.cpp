#include "raytracer/exact_normal.h"

namespace rt::exact {

ExactHit exactHitOf(const ExactRay& ray, const Depth& depth) {
    ExactHit hit;
    hit.field = ray.field;
    hit.rayLevels = ray.field.levels();
    const bool root = depth.rootSign != 0 && hit.field.sign(depth.radicand) != 0;
    if (root) hit.field.extend(depth.radicand);
    const Tower& K = hit.field;
    hit.t = K.lift(depth.base);
    if (root) {
        Number r(size_t{1} << K.levels());
        r[size_t{1} << (K.levels() - 1)] = Rational(depth.rootSign);
        hit.t = K.add(hit.t, r);
    }
    for (int i = 0; i < 3; ++i) {
        hit.origin[i] = K.lift(ray.origin()[i]);
        hit.direction[i] = K.lift(ray.direction()[i]);
    }
    return hit;
}

Vec3 ExactHit::point() const {
    Vec3 p;
    for (int i = 0; i < 3; ++i) p[i] = field.add(origin[i], field.mul(t, direction[i]));
    return p;
}

Number dot(const Tower& field, const Vec3& a, const Vec3& b) {
    return field.add(field.add(field.mul(a[0], b[0]), field.mul(a[1], b[1])), field.mul(a[2], b[2]));
}

Vec3 constantVector(const Tower& field, const Rational* v) {
    return {field.constant(v[0]), field.constant(v[1]), field.constant(v[2])};
}

}  // namespace rt::exact
