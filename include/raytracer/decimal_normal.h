#pragma once
// A triangle's exact normal without GMP, for the common case of vertices written as plain
// decimals: per axis the three coordinates share a power of ten, so the edges are integers
// and so is each component of (b - a) x (c - a), times a power of ten. From those, the
// roundings the triangle keeps (the normal truncated to doubles, the unit normal truncated)
// are found in 80-bit arithmetic with a bound on its error, and whenever that bound cannot
// tell which double is meant, the caller falls back to GMP.

#include <array>
#include <optional>

#include "raytracer/scene_number.h"

namespace rt {

__extension__ typedef __int128 Int128;

struct DecimalNormal {
    Int128 component[3];  // exactly the normal's components, each times 10^exponent[i]
    int exponent[3];
    bool zero() const { return component[0] == 0 && component[1] == 0 && component[2] == 0; }
};

// The normal of the triangle whose corners' exact coordinates are v[0], v[1], v[2]; nullopt
// when a coordinate is not a short decimal or the integers would not fit 128 bits.
std::optional<DecimalNormal> decimalNormal(const std::array<ExactValue, 3>* const v[3]);

// Each component rounded toward zero to a double (as mpq_get_d rounds); nullopt when the
// approximation cannot tell.
std::optional<std::array<double, 3>> truncatedNormal(const DecimalNormal& n);

// The unit normal, each component n_i / |n| rounded toward zero (as exact::unitVector
// rounds); nullopt when the approximation cannot tell. n must not be zero.
std::optional<std::array<double, 3>> truncatedUnitNormal(const DecimalNormal& n);

}  // namespace rt
