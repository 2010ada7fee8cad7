// Puts the Embree baseline's spheres in Morton (Z-curve) order of their centres.
//
// A user-geometry leaf holds primitive ids, not the spheres, so every call of the
// intersector loads one sphere record from our array. In file order (random, for the
// random scenes) that load misses the cache almost every time; in Morton order the
// spheres of one leaf, and of the leaves that neighbouring ray packets visit, share
// cache lines. The sort is linear (a radix sort of 30-bit keys) and parallel.

#pragma once

#include <cstdint>

#include "embree_scene.h"

namespace embree_baseline {

// Spreads the low 10 bits of v so that there are two zero bits between any two (a Morton
// code's coordinate).
uint32_t spreadBits(uint32_t v);

// Reorders scene.spheres and scene.sphereMaterial together.
void sortSpheresByMortonCode(SceneDescription& scene);

}  // namespace embree_baseline
