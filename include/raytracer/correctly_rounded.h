#pragma once
// The transcendental constants a scene asks for, each rounded once, correctly, to the nearest
// double (COURSE.md section 9, rule 7): everything after them is exact arithmetic. Computed
// with MPFR at 256 bits and rounded to nearest: the result is the correctly rounded one unless
// the true value lies within 2^-240 (relative) of a midpoint between two doubles. Multiples of
// 90 degrees give exact results (0, 1, -1).

#include "raytracer/scene_number.h"

namespace rt {

// tan(degrees / 2 * pi / 180).
double tanOfHalfDegrees(const SceneNumber& degrees);

struct SineCosine {
    double sine, cosine;
};
// sin and cos of degrees * pi / 180.
SineCosine sineCosineOfDegrees(const SceneNumber& degrees);

}  // namespace rt
