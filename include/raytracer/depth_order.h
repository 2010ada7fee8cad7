#pragma once

#include "raytracer/depth_origin.h"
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

// t if it lies at or after tmin: decided by t's error bound, or where that cannot tell by
// object's exact depth for the exactly known ray (whose exactDepth applies tmin itself), or
// else by the double as it is.
std::optional<Bounded> atOrAfterTMin(const Ray& ray, const Object3D& object, Bounded t, float tmin);

// Records a hit at t on object in h if t is strictly nearer than h's hit (compareDepths), and
// says whether it did: the last step of every primitive's intersect().
bool recordIfNearer(const Ray& ray, Hit& h, const std::optional<Bounded>& t, const Object3D& object,
                    const Material* material, float tmin);

}  // namespace rt
