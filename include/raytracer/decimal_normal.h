#pragma once
// A triangle's exact normal without GMP, for the common case of vertices written as plain
// decimals: per axis the three coordinates share a power of ten, so the edges are integers
// and so is each component of (b - a) x (c - a), times a power of ten. From those, the
// roundings the triangle keeps (the normal truncated to doubles, the unit normal truncated)
// are found in 80-bit arithmetic with a bound on its error; where that bound leaves two
// doubles, an exact comparison of integers picks one. Only corners that are not short
// decimals (or spread too far in magnitude) leave it to the caller's rationals.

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
// powers of ten are beyond the 80-bit range.
std::optional<std::array<double, 3>> truncatedNormal(const DecimalNormal& n);

// The unit normal, each component n_i / |n| rounded toward zero (as exact::unitVector
// rounds); nullopt in the same case, or for +-1 that is not exactly one. n must not be zero.
std::optional<std::array<double, 3>> truncatedUnitNormal(const DecimalNormal& n);

}  // namespace rt
