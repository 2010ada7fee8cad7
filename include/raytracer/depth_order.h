#pragma once

#include "raytracer/hit.h"
#include "raytracer/object3d.h"
#include "raytracer/robust.h"

namespace rt {

// sign(tA - tB) for a candidate intersection (tA on object a) against the hit recorded in h:
// -1 nearer, +1 farther, 0 exactly equal. Where the error bounds cannot tell and the ray is
// exactly known, both objects' exact depths decide; h without a hit is infinitely far.
int compareDepths(const Ray& ray, Bounded tA, const Object3D& a, const Hit& h, float tmin);
// The same for a candidate at tA = originA + offsetA (depth_origin.h): against a hit from the
// same origin only the offsets are compared.
int compareDepths(const Ray& ray, const DepthOrigin* originA, Bounded offsetA, const Object3D& a,
                  const Hit& h, float tmin);

}  // namespace rt
