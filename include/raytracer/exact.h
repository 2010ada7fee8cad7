#pragma once
// Exact arithmetic for the few decisions floating point cannot make with certainty.
//
// Every quantity of an orthographic render is an algebraic number of a simple kind. With the
// camera's direction D and up U as written in the scene (exact rationals),
//   delta = D.D,   U' = U - (U.D / delta) D,   lambda = U'.U'      (rationals),
// the unit basis is d = D / sqrt(delta), up = U' / sqrt(lambda), horizontal = (D x U') /
// (sqrt(delta) sqrt(lambda)), so every ray origin and direction lies in the field
// K = Q(sqrt(delta), sqrt(lambda)). A sphere's discriminant g lies in K, and its nearest hit
// t = -b - sqrt(g) in K(sqrt(g)). Comparing two hits needs K(sqrt(g1))(sqrt(g2)).
//
// Such fields are towers of quadratic extensions. An element of level k is a + b sqrt(R_k)
// with a, b of level k-1, and its sign follows from signs at level k-1 alone:
//   sign(a + b sqrt(R)) = sign(a)                       if sign(b) is 0 or equals sign(a),
//                       = sign(b)                       if a = 0,
//                       = sign(a) * sign(a^2 - b^2 R)   otherwise.
// This is slow (GMP rationals, exponential in the number of levels) and therefore only ever
// called when a floating-point filter (robust.h) could not decide.

#include <gmpxx.h>

#include <array>
#include <optional>
#include <vector>

#include "raytracer/scene_number.h"

namespace rt {
struct ScreenSample;
}

namespace rt::exact {

using Rational = mpq_class;

Rational toRational(const ExactValue& value);
Rational toRational(const SceneNumber& number);
// The square root of q if it is rational (q a square of rationals), else nothing.
std::optional<Rational> rationalSqrt(const Rational& q);

// An element of a tower of level k: 2^k rational coefficients, the first half the a and the
// second half the b of a + b sqrt(R_k).
using Number = std::vector<Rational>;

class Tower {
public:
    Tower() = default;
    // Adds sqrt(radicand) on top; radicand is an element of the current top level and must be
    // >= 0 (the caller decides that first).
    void extend(Number radicand);

    int levels() const { return static_cast<int>(m_radicands.size()); }
    // The radicand of level k (0 <= k < levels()), an element of level k.
    const Number& radicand(int level) const { return m_radicands[static_cast<size_t>(level)]; }
    // Pads a with zeros so it is an element of the top level.
    Number lift(Number a) const;
    Number constant(const Rational& q) const { return lift(Number{q}); }

    Number add(const Number& a, const Number& b) const;
    Number sub(const Number& a, const Number& b) const;
    Number mul(const Number& a, const Number& b) const;
    Number scale(const Number& a, const Rational& q) const;
    // 1 / a for a != 0 (the caller decides that first): a t that needs a division (a plane's,
    // a triangle's, a perspective ray's unit direction) stays an element of the field.
    Number inverse(const Number& a) const;
    Number div(const Number& a, const Number& b) const { return mul(a, inverse(b)); }
    // a's value to about 200 bits, rounded to double (for a hit whose decisions were exact
    // but whose t the filter could not give: its position, its normal).
    double approximate(const Number& a) const;
    int sign(const Number& a) const;

private:
    Number mulAt(int level, const Rational* a, const Rational* b) const;
    int signAt(int level, const Rational* a) const;
    Number inverseAt(int level, const Rational* a) const;
    mpf_class approximateAt(int level, const Rational* a) const;

    // What is known of each level's radicand, to take shortcuts with it.
    struct Level {
        bool isZero = false;
        bool isRational = false;                 // an element of Q
        std::optional<Rational> rationalRoot;    // its square root, if that is rational too
    };
    std::vector<Number> m_radicands;  // m_radicands[k] has level k
    std::vector<Level> m_levels;
};

// Whether a lies in Q itself: every coefficient but the first is zero.
bool isRational(const Number& a);

using Vec3 = std::array<Number, 3>;

// The frame of parallel rays (an orthographic camera's): their origins are center + u axisU +
// v axisV and their direction is direction, an orthonormal basis. Each axis is a rational
// vector times one element of the field (a square root such as sqrt(delta)): a coordinate
// along it is a rational dot product, scaled once.
struct PlaneFrame {
    struct Axis {
        std::array<Rational, 3> rational;
        Number root;
        // w.axis for a rational vector w.
        Number dot(const Tower& field, const std::array<Rational, 3>& w) const;
        // The axis's coordinate i, as an element of the field.
        Number coordinate(const Tower& field, int i) const { return field.scale(root, rational[i]); }
    };
    std::array<Rational, 3> center;
    Axis axisU, axisV, direction;
    uint64_t id = 0;  // process-wide unique (newRayContextId): what caches of a frame key on
};

// A ray known exactly: origin and direction (a unit vector unless unitDirection is false)
// with coordinates in the tower's top level.
// Rays of a plane frame also carry it and their plane coordinates (u, v): an object may then
// work in the frame, where a sphere's depth takes a few products instead of a dozen, and the
// origin and direction are worked out only if something asks for them. (An ExactRay is a
// temporary of one thread: that lazy evaluation is not synchronised.)
class ExactRay {
public:
    ExactRay() = default;  // the origin of Q, direction zero: for a field to compare in
    ExactRay(Tower field, Vec3 origin, Vec3 direction);
    ExactRay(Tower field, const PlaneFrame& plane, Rational u, Rational v);

    Tower field;
    const PlaneFrame* plane = nullptr;
    Rational u, v;  // with a plane frame
    // Whether direction() is exactly a unit vector (a camera's rays); not in a Transform's
    // object space, where it is M^-1 d, so that t is the world's t.
    bool unitDirection = true;

    const Vec3& origin() const;
    const Vec3& direction() const;

private:
    void buildSpace() const;
    mutable bool m_spaceBuilt = false;
    mutable Vec3 m_origin, m_direction;
};

// Whoever generated a ray (a camera) and can rebuild it exactly from its screen sample.
class RaySource {
public:
    virtual ~RaySource() = default;
    virtual ExactRay exactRay(const ScreenSample& sample) const = 0;
    // The camera's unit view direction, coordinates in the field of ray (one of its rays), for
    // a hit's distance from the image plane; nullopt if it cannot say.
    virtual std::optional<Vec3> exactViewDirection(const ExactRay& /*ray*/) const { return std::nullopt; }
};

// The exact ray parameter of a hit: t = base + rootSign * sqrt(radicand), with base and
// radicand elements of the ray's field and radicand >= 0.
struct Depth {
    Number base;
    Number radicand;
    int rootSign = 0;
};

// sign(a - b).
int compare(const ExactRay& ray, const Depth& a, const Depth& b);
// sign(a - q).
int compare(const ExactRay& ray, const Depth& a, const Rational& q);
// a's value, rounded to double (about 200 bits first).
double approximate(const ExactRay& ray, const Depth& a);
// A double within error of x, an element of field (checked exactly above Q: Tower::approximate
// works at 256 bits, which cancellation can eat into); error is infinite if that fails.
double approximateWithin(const Tower& field, const Number& x, double& error);
// Whether t lies at or after tmin (always for tmin = -infinity): the test every primitive's
// exactDepth applies.
bool atOrAfter(const ExactRay& ray, const Depth& t, float tmin);

// The double nearest to q, ties to even (mpq's get_d truncates).
double nearestDouble(const Rational& q);
// The unit vector v / |v| of a nonzero rational v (3 coordinates), evaluated at 512 bits and
// converted coordinate by coordinate with mpf's get_d (which truncates, within 2u). maxError,
// if given, receives the largest distance of a converted coordinate from its 512-bit value.
std::array<double, 3> unitVector(const Rational* v, double* maxError = nullptr);

}  // namespace rt::exact
