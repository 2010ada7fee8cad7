#pragma once
// An exact depth that a structure measures its rays' t from.
//
// Seen from far away, every t of a scene is large: with the camera 10^14 units back, t is
// about 10^14 and a double holds it only to within about 0.01, far too coarse to tell two
// spheres or two depth bytes apart, so nearly every decision would fall to exact arithmetic.
// Yet moving an orthographic camera back along its axis shifts every t by one exact constant.
// A plane grid (group.cpp) therefore picks one exact depth t0 near its scene and keeps each t
// as t0 + offset: the offsets, and their error bounds, are of the scene's own size however
// far the camera is, and comparisons of two offsets lose nothing to t0.

#include <optional>

#include "raytracer/exact.h"
#include "raytracer/robust.h"

namespace rt {

class DepthOrigin {
public:
    // t0 = scale * sqrt(radicand), radicand > 0 (an orthographic camera's t0 is a rational
    // multiple of the length of its direction vector as written).
    DepthOrigin(exact::Rational scale, exact::Rational radicand);

    const exact::Rational& scale() const { return m_scale; }
    const exact::Rational& radicand() const { return m_radicand; }
    // t0 rounded: |approx().value - t0| <= approx().error.
    const Bounded& approx() const { return m_approx; }
    // q - t0 for a rational q, rounded, with a bound relative to the difference itself
    // (evaluated in as many bits as that takes: q may lie arbitrarily close to t0).
    Bounded offsetOf(const exact::Rational& q) const;
    // origin + offset as a plain t, with its error.
    Bounded total(Bounded offset) const { return m_approx + offset; }

private:
    exact::Rational m_scale, m_radicand;
    Bounded m_approx;
};

// A rational rounded to double: mpq's get_d truncates, so it errs by less than 2u of itself
// (plus the underflow slack).
Bounded roundedRational(const exact::Rational& q);

// An element of a field whose radicands are all rational (a camera's: exact.h), rounded, with
// its error; nothing if a radicand is not rational.
std::optional<Bounded> roundedInField(const exact::Tower& field, const exact::Number& a);

}  // namespace rt
