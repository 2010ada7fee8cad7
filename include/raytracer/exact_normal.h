#pragma once
// A hit known exactly, for the shading decisions doubles cannot make with certainty (a colour
// or normal byte on a boundary, a back face edge-on as far as doubles can tell).
//
// The hit's field is the ray's field extended by the square root in its depth, where the depth
// has one (t = base + rootSign sqrt(radicand), exact.h): then t itself, the hit point o + t d,
// and every primitive's normal there are elements of it.

#include "raytracer/exact.h"

namespace rt::exact {

struct ExactHit {
    Tower field;
    Number t;           // the depth, an element of field
    Vec3 origin;        // the ray's, lifted into field
    Vec3 direction;     // the ray's (unit), lifted into field
    int rayLevels = 0;  // the levels of the ray's own field (field has one more if t has a root)

    Vec3 point() const;  // origin + t direction
};

// A primitive's normal at an exact hit, not normalised, coordinates in the hit's field (a
// struct, not the alias Vec3, so that object3d.h can name it without GMP).
struct NormalVector {
    Vec3 coordinates;
};

ExactHit exactHitOf(const ExactRay& ray, const Depth& depth);

// a . b in field.
Number dot(const Tower& field, const Vec3& a, const Vec3& b);
// The rational vector v, lifted into field.
Vec3 constantVector(const Tower& field, const Rational* v);

}  // namespace rt::exact
