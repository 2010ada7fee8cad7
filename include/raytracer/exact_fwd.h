#pragma once
// The exact types (exact.h) by name only, for interfaces that pass them by reference or return
// them from out-of-line functions: their includers need not see GMP.

namespace rt {
class DepthOrigin;
}

namespace rt::exact {
class ExactRay;
class RaySource;
class Tower;
struct Depth;
struct ExactHit;
struct NormalVector;
}  // namespace rt::exact
