#pragma once
// Blinn-Phong shading in exact arithmetic, for the bytes a floating-point filter (shading.cpp)
// cannot decide: a colour channel c lies within the filter's error of a boundary m / 255.
//
// With n the exact (unnormalised) normal at the hit, L_i = -dir_i / |dir_i| toward light i
// and V = -d (the ray's exact unit direction),
//   N.L_i = -(n . dir_i) / (|n| |dir_i|),   N.H_i = (n . H_i) / (|n| |H_i|),  H_i = L_i + V,
// so c is an element of the hit's field extended by sqrt(n.n), each sqrt(dir_i.dir_i) and each
// sqrt(H_i.H_i): a tower of quadratic extensions (exact.h), except for the specular powers
// (N.H_i)^exponent, which are kept apart. An integer exponent keeps them algebraic (their
// sign test is exact); any other one is decided with rising precision in MPFR interval
// arithmetic (a Ziv loop) up to kMaxPrecisionBits, which gives the right byte unless c lies
// within about 2^-kMaxPrecisionBits of m / 255 (then its nearer side at that precision).

#include <array>
#include <vector>

#include "raytracer/exact.h"
#include "raytracer/exact_normal.h"
#include "raytracer/light.h"
#include "raytracer/material.h"

namespace rt {

// What the shading model is made of, as the scene wrote it.
struct ExactShadingModel {
    struct Light {
        std::array<exact::Rational, 3> direction;  // as written (the light shines along it)
        std::array<exact::Rational, 3> color;
    };
    std::vector<Light> lights;
    std::array<exact::Rational, 3> ambient;  // 1 without lights
    bool specularFix = false;

    ExactShadingModel(const std::vector<DirectionalLight>& lights, const Color& ambientLight, bool specularFix);
};

// A hit's colour before quantisation, exactly: channel j is
//   algebraic_j + sum over powers of coefficient_j * weight * x^exponent
// with algebraic_j, weight and x > 0 elements of field.
struct ExactColor {
    exact::Tower field;
    std::array<exact::Number, 3> algebraic;
    struct Power {
        exact::Number x;       // N.H, certainly positive
        exact::Number weight;  // 1, or N.L with the specular lobe fix
        std::array<exact::Rational, 3> coefficient;  // light colour times ks
    };
    std::vector<Power> powers;
    exact::Rational exponent;
    bool integerExponent = true;
};

// The colour of a hit whose exact normal (facing as shaded: flipped for a back face shaded
// from behind) is normal, an element vector of hit.field.
ExactColor exactColor(const ExactShadingModel& model, const Material& material, const exact::ExactHit& hit,
                      const exact::Vec3& normal);

// sign(alpha + beta * sum of the powers of channel j), for alpha and beta elements of
// color.field: the value a byte boundary test needs (alpha = algebraic_j - m / 255, beta = 1;
// under fog other combinations).
int signOfChannel(const ExactColor& color, int channel, const exact::Number& alpha, const exact::Number& beta);

// The byte floor(255 c_j) clamped to 0..255, given that it lies in [lo, hi] (the filter's).
uint8_t exactColorByte(const ExactColor& color, int channel, int lo, int hi);

// m / 255, the boundary between bytes m - 1 and m.
exact::Rational byteBoundary(int m);

// The largest m in [lo, hi] for which atLeast(m) holds, given that atLeast(lo) does: the
// byte of a monotone value by binary search.
template <typename Predicate>
int largestSatisfying(int lo, int hi, Predicate atLeast) {
    while (lo < hi) {
        const int k = lo + (hi - lo + 1) / 2;
        if (atLeast(k))
            lo = k;
        else
            hi = k - 1;
    }
    return lo;
}

// The precision at which the Ziv loop of a non-integer exponent stops.
inline constexpr long kMaxPrecisionBits = 4096;

}  // namespace rt
