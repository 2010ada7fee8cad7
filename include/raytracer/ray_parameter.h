#pragma once

#include "raytracer/hit.h"
#include "raytracer/ray.h"

namespace rt {

// The ray parameter t of a hit as -t writes it, a 32-bit float. Under the exact method it is
// the exact t (the one the depth byte is decided by) rounded once to the nearest float, ties to
// even; under the other methods, their own t rounded to float (what their depth bytes use).
float rayParameterOf(const Ray& ray, const Hit& hit, float tmin);

}  // namespace rt
