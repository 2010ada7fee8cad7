#include "raytracer/capped_quadric.h"
#include "raytracer/cone.h"
#include "raytracer/cylinder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "raytracer/decimal_normal.h"
#include "raytracer/depth_order.h"
#include "raytracer/exact_normal.h"
#include "raytracer/scene_grammar.h"
#include "raytracer/hit.h"

namespace rt {

namespace {

constexpr float kNoTMin = -std::numeric_limits<float>::infinity();
// The candidates in the order they are tried.
constexpr int kTieOrder[4] = {0, 1, 2, 3};

// -1, 0, +1, or 2 for "the bounds cannot tell".
int signOf(const Bounded& b) {
    if (b.certainlyPositive()) return 1;
    if (b.certainlyNegative()) return -1;
    if (b.value == 0 && b.error == 0) return 0;
    return 2;
}

[[gnu::always_inline]] inline Bounded dot(const Bounded a[3], const Bounded b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// The hits the walk recorded on this thread, with everything the filter's verdict depends on
// (the solid, the ray's doubles and their error bounds, tmin): shading asks the hit solid for
// its normal and the normal's error bound once the walk is done, and this spares both a second
// and a third run of the filter. Same inputs, same verdict: nothing is approximated. A packet
// of rays (a tile of kTile x kBand pixels, renderer.cpp) walks the accelerator before any of
// them is shaded, so each ray has its own slot, chosen by its pixel: the one solid whose hit it
// recorded last (its nearest so far; hits behind it are not kept). Rays from elsewhere share
// the slots by the same rule; a slot overwritten only costs a run of the filter.
struct RememberedHit {
    const void* solid = nullptr;
    double origin[3], direction[3], originError, directionError;
    float tmin;
    int candidate;
};
constexpr int kRememberedSide = 16;  // slots per row and column of pixels: a tile's 8 x 8 fit
thread_local RememberedHit tRemembered[kRememberedSide * kRememberedSide];

// The slot of the ray's pixel: pixel i has numerator 2 i + constant (renderer.cpp's
// pixelSample), so the numerator halved runs through consecutive integers with i.
RememberedHit& slotOf(const Ray& r) {
    const ScreenSample& sample = r.sample();
    const auto column = static_cast<uint64_t>(sample.xNumerator >> 1) % kRememberedSide;
    const auto row = static_cast<uint64_t>(sample.yNumerator >> 1) % kRememberedSide;
    return tRemembered[row * kRememberedSide + column];
}

bool sameInputs(const RememberedHit& m, const void* solid, const Ray& r, float tmin) {
    const RayContext& ctx = r.context();
    const glm::dvec3& o = r.getOrigin();
    const glm::dvec3& d = r.getDirection();
    // Compared as bits would be stricter still; as doubles, -0 and 0 are the same ray, and
    // the filter gives the same verdict for either (no NaN reaches a recorded hit).
    return m.solid == solid && m.tmin == tmin && m.origin[0] == o.x && m.origin[1] == o.y && m.origin[2] == o.z &&
           m.direction[0] == d.x && m.direction[1] == d.y && m.direction[2] == d.z &&
           m.originError == ctx.originError && m.directionError == ctx.directionError;
}

void rememberHit(const void* solid, const Ray& r, float tmin, int candidate) {
    const RayContext& ctx = r.context();
    const glm::dvec3& o = r.getOrigin();
    const glm::dvec3& d = r.getDirection();
    RememberedHit& m = slotOf(r);
    m.solid = solid;
    m.origin[0] = o.x, m.origin[1] = o.y, m.origin[2] = o.z;
    m.direction[0] = d.x, m.direction[1] = d.y, m.direction[2] = d.z;
    m.originError = ctx.originError;
    m.directionError = ctx.directionError;
    m.tmin = tmin;
    m.candidate = candidate;
}

bool rememberedCandidate(const void* solid, const Ray& r, float tmin, int& candidate) {
    const RememberedHit& m = slotOf(r);
    if (!sameInputs(m, solid, r, tmin)) return false;
    candidate = m.candidate;
    return true;
}

}  // namespace

namespace {

// Whether every number of the solid is the shortest decimal of its double.
bool allShortestDecimals(const WrittenQuadric& w) {
    for (int i = 0; i < 3; ++i)
        if (!isShortestDecimal(w.base[i]) || !isShortestDecimal(w.end[i])) return false;
    return isShortestDecimal(w.radius);
}

// The double nearest n 10^e when Clinger's fast path gives it: n and 10^e exact doubles
// (|n| < 2^53, |e| <= 22), so one correctly rounded operation is the nearest double.
std::optional<double> nearestDoubleOf(Int128 n, int e) {
    constexpr Int128 kExactIntegers = Int128{1} << 53;
    if (n >= kExactIntegers || n <= -kExactIntegers || e < -22 || e > 22) return std::nullopt;
    const double v = static_cast<double>(static_cast<int64_t>(n));
    return e >= 0 ? v * kExactPowersOfTen[e] : v / kExactPowersOfTen[-e];
}

// geometryOf in integers, for decimals of few digits: base and end scaled to their least
// exponent, whose differences (the axis) and their squares are exact in 128 bits; nothing if
// the numbers are not such decimals or a result is not a fast-path case.
std::optional<QuadricGeometry> decimalGeometry(const WrittenQuadric& w) {
    const ExactValue* coordinates[6] = {&w.base.x.exact, &w.base.y.exact, &w.base.z.exact,
                                        &w.end.x.exact,  &w.end.y.exact,  &w.end.z.exact};
    int least = 0;
    for (int i = 0; i < 6; ++i) {
        if (coordinates[i]->kind() != ExactValue::Kind::Decimal) return std::nullopt;
        least = i == 0 ? coordinates[i]->exponent() : std::min(least, coordinates[i]->exponent());
    }
    // A canonical significand has at most 18 digits: scaled by at most 10^18 it stays below 2^127.
    auto scaled = [least](const ExactValue& v) -> std::optional<Int128> {
        const int shift = v.exponent() - least;
        if (shift > 18) return std::nullopt;
        Int128 n = v.significand();
        for (int k = 0; k < shift; ++k) n *= 10;
        return n;
    };
    QuadricGeometry g;
    Int128 axis2 = 0;
    g.degenerate = true;
    for (int i = 0; i < 3; ++i) {
        const auto b = scaled(*coordinates[i]), e = scaled(*coordinates[3 + i]);
        if (!b || !e) return std::nullopt;
        const Int128 difference = *e - *b;
        const auto rounded = nearestDoubleOf(difference, least);
        if (!rounded) return std::nullopt;  // then |difference| < 2^53, and its square is exact
        g.axis[i] = *rounded;
        axis2 += difference * difference;
        if (difference != 0) g.degenerate = false;
        g.base[i] = w.base[i].value;
        g.end[i] = w.end[i].value;
    }
    const ExactValue& r = w.radius.exact;
    if (r.kind() != ExactValue::Kind::Decimal) return std::nullopt;
    const auto aa = nearestDoubleOf(axis2, 2 * least);
    const auto rr = nearestDoubleOf(Int128{r.significand()} * r.significand(), 2 * r.exponent());
    if (!aa || !rr) return std::nullopt;
    g.axis2 = *aa;
    g.radius2 = *rr;
    g.radius = w.radius.value;
    return g;
}

}  // namespace

QuadricGeometry geometryOf(const WrittenQuadric& w) {
    if (auto g = decimalGeometry(w)) return *g;
    QuadricGeometry g;
    exact::Rational axis2;
    for (int i = 0; i < 3; ++i) {
        const exact::Rational axis = exact::toRational(w.end[i]) - exact::toRational(w.base[i]);
        g.base[i] = w.base[i].value;
        g.end[i] = w.end[i].value;
        g.axis[i] = exact::nearestDouble(axis);
        axis2 += axis * axis;
    }
    g.axis2 = exact::nearestDouble(axis2);
    g.degenerate = axis2 == 0;
    const exact::Rational r = exact::toRational(w.radius);
    g.radius = w.radius.value;
    g.radius2 = exact::nearestDouble(r * r);
    return g;
}

CappedQuadric::CappedQuadric(const char* what, const char* endName, const SceneVec3& base, const SceneVec3& end,
                             const SceneNumber& radius, bool endCap, const Material* material)
    : CappedQuadric(what, endName, geometryOf(WrittenQuadric{base, end, radius}),
                    allShortestDecimals(WrittenQuadric{base, end, radius})
                        ? nullptr
                        : std::make_unique<const WrittenQuadric>(WrittenQuadric{base, end, radius}),
                    endCap, material) {}

CappedQuadric::CappedQuadric(const char* what, const char* endName, const QuadricGeometry& g,
                             std::unique_ptr<const WrittenQuadric> written, bool endCap, const Material* material)
    : Object3D(material),
      m_base(g.base),
      m_axis(g.axis),
      m_axis2(g.axis2),
      m_radius2Double(g.radius2),
      m_end(g.end),
      m_radius(g.radius),
      m_written(std::move(written)) {
    if (g.degenerate) throw std::invalid_argument(std::string(what) + " base and " + endName + " must differ");
    // A positive double is the rounding of a positive number only; 0 or less is decided exactly.
    if (!(g.radius > 0) && exact::toRational(this->written().radius) <= 0)
        throw std::invalid_argument(std::string(what) + " radius must be positive");
    m_cap2Double[0] = m_radius2Double;
    m_cap2Double[1] = endCap ? m_radius2Double : -1.0;
    m_boundRadius = std::fabs(m_radius) * (1 + 1e-15);
    // A sphere about the axis's midpoint holding the whole solid, widened by the rounding of
    // the midpoint and of the half length (both far below the widening).
    double slack = 1e-300;
    for (int i = 0; i < 3; ++i) {
        m_boundCentre[i] = m_base[i] + 0.5 * m_axis[i];
        slack += 4 * kUnitRoundoff * (std::fabs(m_base[i]) + std::fabs(m_axis[i]));
    }
    const double boundRadius = std::sqrt(0.25 * m_axis2 + m_boundRadius * m_boundRadius) * (1 + 1e-12) + slack;
    m_boundSphereRadius = boundRadius;
}

CappedQuadric::~CappedQuadric() { delete m_exactData.load(std::memory_order_acquire); }

WrittenQuadric CappedQuadric::written() const {
    if (m_written) return *m_written;
    auto number = [](double v) { return SceneNumber(v, ExactValue::shortestDecimalOf(v)); };
    return {SceneVec3(number(m_base.x), number(m_base.y), number(m_base.z)),
            SceneVec3(number(m_end.x), number(m_end.y), number(m_end.z)), number(m_radius)};
}

const CappedQuadric::ExactData& CappedQuadric::exactData() const {
    if (const ExactData* data = m_exactData.load(std::memory_order_acquire)) return *data;
    const WrittenQuadric w = written();
    auto data = std::make_unique<ExactData>();
    for (int i = 0; i < 3; ++i) {
        data->base[i] = exact::toRational(w.base[i]);
        data->axis[i] = exact::toRational(w.end[i]) - data->base[i];
    }
    data->axis2 = data->axis[0] * data->axis[0] + data->axis[1] * data->axis[1] + data->axis[2] * data->axis[2];
    const exact::Rational r = exact::toRational(w.radius);
    data->radius2 = r * r;
    data->cap2[0] = data->radius2;
    data->cap2[1] = m_cap2Double[1] < 0 ? exact::Rational(-1) : data->radius2;
    // Another thread may have got there first: then its data stays, and this is dropped.
    const ExactData* expected = nullptr;
    if (m_exactData.compare_exchange_strong(expected, data.get(), std::memory_order_acq_rel)) return *data.release();
    return *expected;
}

// The solid is the convex hull of its base disc and its end disc (a cylinder's) or apex (a
// cone's), so its box is theirs. A disc of radius r about the unit axis reaches r sqrt(1 -
// a_i^2 / a.a) = r sqrt((a_j^2 + a_k^2) / a.a) along coordinate i: far less than r for a
// slanted solid, and tighter boxes mean fewer rays offered to the filter by the accelerators.
// That factor is taken from the axis as rounded (each coordinate within u of the exact one,
// a.a too), with no cancellation: within a few u relative of the exact one, widened by 1e-12
// relative; the radius bound m_boundRadius and the absolute pad (the rounding of the ends, as
// before) hold the rest.
BoundingBox CappedQuadric::boundingBox() const {
    BoundingBox box;
    const glm::dvec3 end = m_base + m_axis;
    const bool endIsDisc = m_cap2Double[1] >= 0;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        const double across = m_axis[j] * m_axis[j] + m_axis[k] * m_axis[k];
        // An axis too short to square without underflow keeps the full radius.
        const double reach = m_axis2 > 1e-200 ? std::min(1.0, squareRoot(across / m_axis2) * (1 + 1e-12)) : 1.0;
        const double disc = m_boundRadius * reach * (1 + 1e-12);
        const double lo = std::min(m_base[i] - disc, endIsDisc ? end[i] - disc : end[i]);
        const double hi = std::max(m_base[i] + disc, endIsDisc ? end[i] + disc : end[i]);
        const double pad = 1e-12 * (std::fabs(lo) + std::fabs(hi) + m_boundRadius) + 1e-300;
        box.min[i] = lo - pad;
        box.max[i] = hi + pad;
    }
    return box;
}

// Whether A t^2 + 2 B t + C is certainly of one sign (not zero) for every t between the cap
// planes s = 0 and s = a.a, so the side has no hit on the solid whatever its roots are. This
// settles rays (nearly) parallel to the axis, where A is about 0 and the roots cannot be
// bounded: an axis-parallel view of a cylinder. From the cap plane at tA, over span = tB - tA,
// the polynomial is its tangent line f(tA) + f'(tA) (t - tA) plus A (t - tA)^2, which is at
// most |A| span^2 either way; the tangent line is extreme at the ends.
bool CappedQuadric::sideOfOneSignWithin(const Coefficients& q, const Bounded& wa, const Bounded& da,
                                        const Bounded& aa) {
    const int sda = signOf(da);
    if (sda == 0 || sda == 2) return false;
    const Bounded tA = -wa / da, tB = (aa - wa) / da;
    const Bounded span = tB - tA;
    const Bounded slope = q.a * tA + q.b;  // f'(tA) / 2
    const Bounded fA = (slope + q.b) * tA + q.c;
    const Bounded fB = fA + (slope + slope) * span;  // the tangent line at tB
    const Bounded curve = Bounded{std::fabs(q.a.value), q.a.error} * span * span;
    const Bounded bend = exactly(roundBoundUp(curve.value + curve.error));
    if ((fA - bend).certainlyPositive() && (fB - bend).certainlyPositive()) return true;
    return (fA + bend).certainlyNegative() && (fB + bend).certainlyNegative();
}

// Whether the exact ray's line certainly misses the bounding sphere (centre c, radius R): most
// rays that reach a solid through the accelerator pass it by, and this decides them in plain
// doubles with one bound derived here (a static filter), before any Bounded arithmetic. The
// line o* + t d* is at distance |f* x d*| / |d*| from c, f* = c - o*, with |o* - o| <= eo and
// |d* - d| <= ed per coordinate (sqrt(3) eo, sqrt(3) ed in norm). With f = fl(c - o) (within 2u
// |f| of c - o) and X, F, D the norms |x|, |f|, |d| of the computed cross product x = f x d
// and of f and d (each cross coordinate errs by at most gamma(2) |f| |d|: X is within
// 1e-14 F D of |f x d|),
//   |f* x d*| >= X - 1e-14 F D - sqrt(3) eo (D + sqrt(3) ed) - sqrt(3) ed F (1 + 2u),
//   |d*| <= D + sqrt(3) ed,
// so the line misses if X exceeds R (D + 2 ed) + E, E = 1e-14 F D + 2 eo (D + 2 ed) + 2 ed F.
// That is decided without a square root: squared, with X^2 >= x.x (1 - 4u) and D^2 <= d.d
// (1 + 4u) for the computed sums, and in the small terms the L1 norms F1 >= F and D1 >= D:
//   (R (D + 2 ed) + E)^2 <= R^2 (d.d (1 + 4u) + 4 ed D1 + 4 ed^2) + 2 R (D1 + 2 ed) E1 + E1^2
// with E1 = E at F1, D1; all of its terms positive, it is computed within a few u and widened
// by 1e-14 relative.
bool CappedQuadric::missesBoundingSphere(const glm::dvec3& o, const glm::dvec3& d, double eo, double ed) const {
    const double f0 = m_boundCentre.x - o.x, f1 = m_boundCentre.y - o.y, f2 = m_boundCentre.z - o.z;
    const double x0 = f1 * d.z - f2 * d.y, x1 = f2 * d.x - f0 * d.z, x2 = f0 * d.y - f1 * d.x;
    const double XX = x0 * x0 + x1 * x1 + x2 * x2;
    const double DD = d.x * d.x + d.y * d.y + d.z * d.z;
    const double F1 = std::fabs(f0) + std::fabs(f1) + std::fabs(f2);
    const double D1 = std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z);
    const double R = m_boundSphereRadius;
    const double reach1 = D1 + 2 * ed;
    const double E1 = 1e-14 * F1 * D1 + 2 * eo * reach1 + 2 * ed * F1;
    const double bound2 = (R * R * (DD * (1 + 4 * kUnitRoundoff) + 4 * ed * D1 + 4 * ed * ed) + 2 * R * reach1 * E1 + E1 * E1) *
                              (1 + 1e-14) + 1e-300;
    return XX * (1 - 4 * kUnitRoundoff) > bound2;
}

namespace {

// The plain-double stage of filteredAs (below) bounds its errors a priori, from two numbers per
// formula worked out once for the formula as written, and one magnitude per formula per ray.
//
// Every input x (w = o - base as computed, d, a, a.a, r^2) has a double x~ and a bound m_x on
// both |x~| and the exact |x|, with |x~ - x| <= delta m_x (one delta for all of them: the
// largest ratio). A formula as coefficients() evaluates it, expanded, is a sum of monomials
// c x_1 ... x_k of degree at most k; swapping the exact inputs for the doubles moves each
// monomial by at most k delta |c| m_1 ... m_k (a telescoping sum), and evaluating it in doubles
// multiplies each monomial by at most n factors (1 + e), |e| <= u (Higham, section 3.1), where
// n counts the roundings a monomial meets: one more than the larger count of a sum's operands,
// one more than the sum of a product's (its monomials are products of both operands'). So the
// double is within (k delta + gamma(n)) M of the exact value, where M is the formula evaluated
// on the bounds m with every subtraction an addition: an upper bound of the sum of its
// monomials' magnitudes. M is computed in doubles too, from positive terms only, as are the m
// (each within u of its exact bound): together within gamma(2 n + 20), below 1e-11 relative.
// Gradual underflow adds at most 2^-1075 per operation, magnified by at most the later
// factors; with every per-coordinate bound within [2^-20, 2^20] (and r^2 within [2^-40, 2^40])
// that stays below 2^-780, far below kPlainUnderflow, which each bound adds (and which is
// itself far below u M, M being at least 2^-20 per degree).
struct Magnitude {
    double value;
};
constexpr Magnitude operator+(Magnitude a, Magnitude b) { return {a.value + b.value}; }
constexpr Magnitude operator-(Magnitude a, Magnitude b) { return {a.value + b.value}; }
constexpr Magnitude operator*(Magnitude a, Magnitude b) { return {a.value * b.value}; }

// A formula's degree k and rounding count n (above).
struct Shape {
    int degree = 0, depth = 0;
};
constexpr Shape operator+(Shape a, Shape b) { return {std::max(a.degree, b.degree), std::max(a.depth, b.depth) + 1}; }
constexpr Shape operator-(Shape a, Shape b) { return a + b; }
constexpr Shape operator*(Shape a, Shape b) { return {a.degree + b.degree, a.depth + b.depth + 1}; }

// The shapes of A and of the discriminant B^2 - A C as Solid::coefficients and filteredAs
// write them: a dot product of two 3-vectors has degree 2 and count 3, a.a and r^2 are inputs.
struct SideShapes {
    Shape a, disc;
};
template <typename Solid>
constexpr SideShapes sideShapesOf() {
    const Shape dot{2, 3}, input{1, 0};
    Shape a, b, c;
    Solid::coefficients(dot, dot, dot, dot, dot, input, input, a, b, c);
    return {a, b * b - a * c};
}

constexpr double kPlainUnderflow = 0x1p-600;

// The bound (k delta + gamma(n)) M of a formula of the given shape, widened for its own
// roundings (all of positive terms).
[[gnu::always_inline]] inline double plainBound(Shape shape, double delta, double magnitude) {
    return (shape.degree * delta + gamma(shape.depth)) * magnitude * (1 + 1e-11) + kPlainUnderflow;
}

}  // namespace

template <typename Solid>
CappedQuadric::Verdict CappedQuadric::filteredAs(const Ray& r, float tmin, int& candidate, Bounded& tBest) const {
    const RayContext& ctx = r.context();
    const glm::dvec3& o = r.getOrigin();
    const glm::dvec3& dir = r.getDirection();
    if (missesBoundingSphere(o, dir, ctx.originError, ctx.directionError)) return Verdict::Miss;
    {
        // The plain-double stage: the same doubles as the Bounded stage below (the same
        // operations in the same order), with a priori bounds (plainBound above). It settles
        // the commonest case, a ray that passes the bounding sphere but misses the side's
        // region, and leaves everything else to the Bounded stage. (Settling hits here too
        // was measured slower: its root's bound is loose enough to send depth bytes and depth
        // orders to the exact path, and tightening it costs what the stage saves.)
        double wv[3], dv[3];
        double wMax = 0, dMax = 0, aMax = 0, wError = 0;
        for (int i = 0; i < 3; ++i) {
            wv[i] = o[i] - m_base[i];
            dv[i] = dir[i];
            wMax = std::max(wMax, std::fabs(wv[i]));
            dMax = std::max(dMax, std::fabs(dv[i]));
            aMax = std::max(aMax, std::fabs(m_axis[i]));
            // The exact base within u of it, the subtraction's rounding within u of w~.
            wError = std::max(wError, std::fabs(m_base[i]) + std::fabs(wv[i]));
        }
        wError = (ctx.originError + kUnitRoundoff * wError) * (1 + 4 * kUnitRoundoff);
        const double mw = wMax + wError, md = dMax + ctx.directionError, ma = aMax * (1 + 2 * kUnitRoundoff);
        const double maa = m_axis2 * (1 + 2 * kUnitRoundoff), mr2 = m_radius2Double * (1 + 4 * kUnitRoundoff);
        // a, a.a and r^2 within 2u of their bounds; w and d within their errors.
        const double delta =
            std::max({wError / mw, ctx.directionError / md, 2 * kUnitRoundoff}) * (1 + 4 * kUnitRoundoff);
        constexpr double lo = 0x1p-20, hi = 0x1p20;
        if (mw >= lo && mw <= hi && md >= lo && md <= hi && ma >= lo && ma <= hi && mr2 >= lo * lo &&
            mr2 <= hi * hi && delta < 1e-6) {
            auto dot3 = [](const double* x, const double* y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
            const double av[3] = {m_axis[0], m_axis[1], m_axis[2]};
            const double dd = dot3(dv, dv), da = dot3(dv, av), wd = dot3(wv, dv), wa = dot3(wv, av),
                         ww = dot3(wv, wv);
            double qa, qb, qc;
            Solid::coefficients(dd, da, wd, wa, ww, m_axis2, m_radius2Double, qa, qb, qc);
            // Each dot product's magnitude: 3 times the product of its vectors' bounds.
            const Magnitude Mdd{3 * md * md}, Mda{3 * md * ma}, Mwd{3 * mw * md}, Mwa{3 * mw * ma}, Mww{3 * mw * mw};
            Magnitude Ma{0}, Mb{0}, Mc{0};
            Solid::coefficients(Mdd, Mda, Mwd, Mwa, Mww, Magnitude{maa}, Magnitude{mr2}, Ma, Mb, Mc);
            constexpr SideShapes shapes = sideShapesOf<Solid>();
            static_assert(shapes.disc.depth < 1000 && shapes.disc.degree <= 10, "plainBound's premises");
            const double errorA = plainBound(shapes.a, delta, Ma.value);
            if (qa > errorA) {
                const double disc = qb * qb - qa * qc;
                const double errorDisc = plainBound(shapes.disc, delta, (Mb * Mb + Ma * Mc).value);
                // A > 0 and no real root: the side's region is never entered (as below).
                if (disc < -errorDisc) return Verdict::Miss;
            }
        }
    }
    Bounded w[3], d[3], a[3];
    for (int i = 0; i < 3; ++i) {
        w[i] = Bounded{o[i], ctx.originError} - Bounded{m_base[i], kUnitRoundoff * std::fabs(m_base[i])};
        d[i] = Bounded{dir[i], ctx.directionError};
        a[i] = Bounded{m_axis[i], kUnitRoundoff * std::fabs(m_axis[i])};
    }
    const Bounded aa{m_axis2, kUnitRoundoff * m_axis2};
    const Bounded dd = dot(d, d);
    const Bounded da = dot(d, a), wd = dot(w, d), wa = dot(w, a), ww = dot(w, w);
    // The side's quadratic, as CappedQuadricOf<Solid>::side gives it (inlined here).
    Coefficients q;
    Solid::coefficients(dd, da, wd, wa, ww, aa, Bounded{m_radius2Double, 2 * kUnitRoundoff * m_radius2Double}, q.a,
                        q.b, q.c);

    std::array<std::optional<Bounded>, 4> t;  // the candidates that are hits
    // The side's roots, where the axial coordinate is within the solid.
    const int sa = signOf(q.a);
    const bool sideClear = (sa == 2 || signOf(q.b * q.b - q.a * q.c) == 2) && sideOfOneSignWithin(q, wa, da, aa);
    if (sa == 2 && !sideClear) return Verdict::Unsure;
    std::array<std::optional<Bounded>, 2> roots;
    Bounded root;             // sqrt of the discriminant, where there are two roots
    bool secondRoot = false;  // whether roots[1] is still to be worked out
    if (sideClear) {
        // No root of the side between the cap planes: only the caps can be hit.
    } else if (sa != 0) {
        const Bounded disc = q.b * q.b - q.a * q.c;
        const int sd = signOf(disc);
        if (sd == 2) return Verdict::Unsure;
        // A > 0 and no real root: the side's function is positive all along the ray, which
        // then never enters the region it bounds. That region holds the whole solid (the caps
        // too: each cap disc lies where the function is <= 0), so the ray misses it.
        if (sd < 0 && sa > 0) return Verdict::Miss;
        if (sd >= 0) {
            // The nearer root first; the farther one only if the nearer does not settle it.
            root = sqrtOfNonNegative(disc);
            roots[0] = sa > 0 ? (-q.b - root) / q.a : (-q.b + root) / q.a;
            secondRoot = true;
        }
    } else {
        const int sb = signOf(q.b);
        if (sb == 2) return Verdict::Unsure;
        if (sb != 0) roots[0] = -q.c / (q.b + q.b);
    }
    if (sa > 0 && roots[0]) {
        // The ray enters the side's region at its smaller root when A > 0 (the quadratic is
        // negative, inside, between the roots); where that point is certainly between the cap
        // planes, not on them, the ray enters the solid there, and the solid being convex,
        // every other candidate is strictly farther: the nearest hit at t >= tmin if the root
        // certainly is at or after tmin. (Most hits are this one; the caps need not be tried.)
        const Bounded s = wa + *roots[0] * da;
        if (signOf(s) == 1 && signOf(aa - s) == 1 &&
            (tmin == kNoTMin || certainSignOfDifference(*roots[0], exactly(static_cast<double>(tmin))) > 0)) {
            candidate = 0;
            tBest = *roots[0];
            return Verdict::Hit;
        }
    }
    if (secondRoot) roots[1] = sa > 0 ? (-q.b + root) / q.a : (-q.b - root) / q.a;
    for (int k = 0; k < 2; ++k) {
        if (!roots[k]) continue;
        const Bounded s = wa + *roots[k] * da;
        const int lo = signOf(s), hi = signOf(aa - s);
        if (lo == 2 || hi == 2) return Verdict::Unsure;
        if (lo >= 0 && hi >= 0) t[k] = roots[k];
    }
    // The caps.
    const int sda = signOf(da);
    if (sda == 2) return Verdict::Unsure;
    if (sda != 0) {
        for (int k = 0; k < 2; ++k) {
            if (m_cap2Double[k] < 0) continue;
            const Bounded sk = k == 0 ? exactly(0.0) : aa;
            const Bounded tk = (sk - wa) / da;
            Bounded p[3];
            for (int i = 0; i < 3; ++i) p[i] = w[i] + tk * d[i];
            const Bounded radial = dot(p, p) * aa - sk * sk -
                                   Bounded{m_cap2Double[k], kUnitRoundoff * m_cap2Double[k]} * aa;
            const int sr = signOf(radial);
            if (sr == 2) return Verdict::Unsure;
            if (sr <= 0) t[2 + k] = tk;
        }
    }
    // At or after tmin, and the nearest (on the rim a cap and the side meet at the same t:
    // the exact path tells, and normalAt picks the face the ray sees).
    candidate = -1;
    for (const int k : kTieOrder) {
        if (!t[k]) continue;
        if (tmin != kNoTMin) {
            const int s = certainSignOfDifference(*t[k], exactly(static_cast<double>(tmin)));
            if (s == 0) return Verdict::Unsure;
            if (s < 0) continue;
        }
        if (candidate < 0) {
            candidate = k;
            tBest = *t[k];
            continue;
        }
        const int s = certainSignOfDifference(*t[k], tBest);
        if (s == 0) return Verdict::Unsure;  // too close to tell (or equal: the rim)
        if (s < 0) {
            candidate = k;
            tBest = *t[k];
        }
    }
    return candidate < 0 ? Verdict::Miss : Verdict::Hit;
}

template CappedQuadric::Verdict CappedQuadric::filteredAs<Cylinder>(const Ray&, float, int&, Bounded&) const;
template CappedQuadric::Verdict CappedQuadric::filteredAs<Cone>(const Ray&, float, int&, Bounded&) const;

std::optional<std::pair<int, exact::Depth>> CappedQuadric::exactNearest(const exact::ExactRay& ray, float tmin,
                                                                        std::vector<int>* tied) const {
    const exact::Tower& K = ray.field;
    const ExactData& e = exactData();
    auto constant = [&K](const exact::Rational& q) { return FieldScalar{&K, K.constant(q)}; };
    FieldScalar w[3], d[3], a[3];
    for (int i = 0; i < 3; ++i) {
        w[i] = FieldScalar{&K, ray.origin()[i]} - constant(e.base[i]);
        d[i] = FieldScalar{&K, ray.direction()[i]};
        a[i] = constant(e.axis[i]);
    }
    auto dot3 = [](const FieldScalar* x, const FieldScalar* y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
    const FieldScalar aa = constant(e.axis2);
    const FieldScalar dd = dot3(d, d), da = dot3(d, a), wd = dot3(w, d), wa = dot3(w, a), ww = dot3(w, w);
    const ExactCoefficients q = side(dd, da, wd, wa, ww);
    auto rational = [&K](const FieldScalar& x) {
        exact::Depth depth;
        depth.base = x.value;
        depth.radicand = K.constant(0);
        depth.rootSign = 0;
        return depth;
    };

    std::array<std::optional<exact::Depth>, 4> t;
    std::array<std::optional<exact::Depth>, 2> roots;
    const int sa = K.sign(q.a.value);
    if (sa != 0) {
        const FieldScalar disc = q.b * q.b - q.a * q.c;
        if (K.sign(disc.value) >= 0) {
            const exact::Number inverse = K.inverse(q.a.value);
            exact::Depth lo;
            lo.base = K.scale(K.mul(q.b.value, inverse), -1);
            lo.radicand = K.mul(disc.value, K.mul(inverse, inverse));
            lo.rootSign = -1;
            exact::Depth hi = lo;
            hi.rootSign = 1;
            roots = {lo, hi};
        }
    } else if (K.sign(q.b.value) != 0) {
        roots[0] = rational(FieldScalar{&K, K.scale(K.div(q.c.value, q.b.value), exact::Rational(-1, 2))});
    }
    const int sda = K.sign(da.value);
    for (int k = 0; k < 2; ++k) {
        if (!roots[k]) continue;
        bool inside;
        if (sda == 0) {
            inside = K.sign(wa.value) >= 0 && K.sign((aa - wa).value) >= 0;
        } else {
            const exact::Number inverse = K.inverse(da.value);
            const exact::Depth t0 = rational(FieldScalar{&K, K.scale(K.mul(wa.value, inverse), -1)});
            const exact::Depth t1 = rational(FieldScalar{&K, K.mul((aa - wa).value, inverse)});
            inside = exact::compare(ray, *roots[k], t0) * sda >= 0 && exact::compare(ray, *roots[k], t1) * sda <= 0;
        }
        if (inside) t[k] = roots[k];
    }
    if (sda != 0) {
        const exact::Number inverse = K.inverse(da.value);
        for (int k = 0; k < 2; ++k) {
            if (e.cap2[k] < 0) continue;
            const FieldScalar sk = k == 0 ? constant(0) : aa;
            const FieldScalar tk{&K, K.mul((sk - wa).value, inverse)};
            FieldScalar p[3];
            for (int i = 0; i < 3; ++i) p[i] = w[i] + tk * d[i];
            const FieldScalar radial = dot3(p, p) * aa - sk * sk - constant(e.cap2[k]) * aa;
            if (K.sign(radial.value) <= 0) t[2 + k] = rational(tk);
        }
    }
    int best = -1;
    for (const int k : kTieOrder) {
        if (!t[k] || !exact::atOrAfter(ray, *t[k], tmin)) continue;
        if (best < 0 || exact::compare(ray, *t[k], *t[best]) < 0) best = k;
    }
    if (best < 0) return std::nullopt;
    if (tied) {
        tied->clear();
        for (int k = 0; k < 4; ++k)
            if (t[k] && exact::atOrAfter(ray, *t[k], tmin) &&
                exact::compare(ray, *t[k], *t[best]) == 0)
                tied->push_back(k);
    }
    return std::make_pair(best, *t[best]);
}

std::optional<exact::Depth> CappedQuadric::exactDepth(const exact::ExactRay& ray, float tmin) const {
    auto nearestHit = exactNearest(ray, tmin);
    if (!nearestHit) return std::nullopt;
    return nearestHit->second;
}

template <typename Solid>
bool CappedQuadric::intersectAs(const Ray& r, Hit& h, float tmin) {
    int candidate = -1;
    Bounded t;
    const Verdict v = filteredAs<Solid>(r, tmin, candidate, t);
    if (v == Verdict::Miss) return false;
    if (v == Verdict::Unsure) {
        const RayContext& ctx = r.context();
        if (!ctx.exactSource || !ctx.arithmetic.exact) return false;
        const exact::ExactRay ray = ctx.exactSource->exactRay(r.sample());
        const auto exactHit = exactNearest(ray, tmin);
        if (!exactHit) return false;
        // The decisions were exact; t itself is their exact root, rounded (its error is not
        // bounded here: an infinite bound sends whatever depends on it to exact arithmetic).
        t = Bounded{exact::approximate(ray, exactHit->second), std::numeric_limits<double>::infinity()};
    }
    if (!recordIfNearer(r, h, t, *this, m_material, tmin)) return false;
    if (v == Verdict::Hit) rememberHit(this, r, tmin, candidate);
    return true;
}

template bool CappedQuadric::intersectAs<Cylinder>(const Ray&, Hit&, float);
template bool CappedQuadric::intersectAs<Cone>(const Ray&, Hit&, float);

glm::dvec3 CappedQuadric::normalAt(const Ray& ray, const Hit& hit, float tmin) const {
    // Which surface was hit; on a rim (a cap and the side at exactly the same t) the one whose
    // face the ray sees, so a closed solid shows no black rim.
    const glm::dvec3 unitAxis = m_axis / std::sqrt(m_axis2);
    auto normalOf = [&](int k) -> glm::dvec3 {
        if (k == 2) return -unitAxis;
        if (k == 3) return unitAxis;
        const glm::dvec3 n = sideNormal(ray.pointAtParameter(hit.getT()) - m_base);
        const double length = std::sqrt(glm::dot(n, n));
        // No gradient only at a cone's apex, where outward is along the axis.
        return length > 0 ? n / length : unitAxis;
    };
    int candidate = -1;
    Bounded t;
    if (rememberedCandidate(this, ray, tmin, candidate) || filtered(ray, tmin, candidate, t) == Verdict::Hit)
        return normalOf(candidate);  // one candidate: its normal, whichever way it faces
    std::vector<int> candidates;
    const RayContext& ctx = ray.context();
    if (ctx.exactSource && ctx.arithmetic.exact)
        exactNearest(ctx.exactSource->exactRay(ray.sample()), tmin, &candidates);
    if (candidates.empty()) candidates.push_back(0);
    for (const int k : candidates) {
        const glm::dvec3 n = normalOf(k);
        if (glm::dot(n, ray.getDirection()) <= 0) return n;
    }
    return normalOf(candidates.front());
}

std::optional<exact::NormalVector> CappedQuadric::exactNormal(const exact::ExactRay& ray, const exact::ExactHit& hit,
                                                              float tmin) const {
    std::vector<int> tied;
    if (!exactNearest(ray, tmin, &tied) || tied.empty()) return std::nullopt;
    const exact::Tower& K = hit.field;
    const ExactData& e = exactData();
    const exact::Vec3 p = hit.point();
    exact::Vec3 w;
    for (size_t i = 0; i < 3; ++i) w[i] = K.sub(p[i], K.constant(e.base[i]));
    const exact::Vec3 axis = exact::constantVector(K, e.axis);
    auto normalOf = [&](int k) {
        if (k == 3) return axis;
        if (k == 2) {
            exact::Vec3 n;
            for (size_t i = 0; i < 3; ++i) n[i] = K.scale(axis[i], exact::Rational(-1));
            return n;
        }
        exact::Vec3 n = sideNormal(K, w);
        // No gradient only at a cone's apex, where outward is along the axis.
        if (K.sign(n[0]) == 0 && K.sign(n[1]) == 0 && K.sign(n[2]) == 0) return axis;
        return n;
    };
    for (const int k : tied) {
        exact::Vec3 n = normalOf(k);
        if (K.sign(exact::dot(K, hit.direction, n)) <= 0) return exact::NormalVector{std::move(n)};
    }
    return exact::NormalVector{normalOf(tied.front())};
}

// normalAt's normal, from the face filtered() names: on a cap +-a / |a| in doubles, within a few
// roundings (3.5u relative) of the exact unit axis; on the side its gradient n at w = p - base
// with p = o + t d, normalised. Each coordinate of w errs by at most
// eo + |t| ed + et (|d_i| + ed) plus the roundings of t d_i, the sum, the base and the
// difference (4u of the magnitudes involved, as for a sphere); the gradient in Bounded
// arithmetic at those bounds holds the exact one, so |n - exact| <= E per coordinate with E
// the distance of normalAt's doubles from that enclosure plus its bound. The exact gradient
// is then at least |n| - sqrt(3) E long, and normalising maps the error to at most
// 2 sqrt(3) E / that, plus the normalisation's own roundings (gamma(4)).
double CappedQuadric::normalError(const Ray& ray, const Hit& hit, float tmin) const {
    constexpr double kNothingKnown = 2.0;
    int candidate = -1;
    Bounded tFiltered;
    if (!rememberedCandidate(this, ray, tmin, candidate) && filtered(ray, tmin, candidate, tFiltered) != Verdict::Hit)
        return kNothingKnown;
    if (candidate >= 2) return gamma(6);
    const RayContext& ctx = ray.context();
    const double t = hit.getT();
    double et = hit.getTError();
    if (!std::isfinite(t) || !std::isfinite(et)) return kNothingKnown;
    const glm::dvec3& o = ray.getOrigin();
    const glm::dvec3& d = ray.getDirection();
    {
        // The root's bound from filtered() can be far looser than the ray's uncertainty (1e-8
        // against 1e-12, far from the solid): one interval Newton step tightens it. The side's
        // quadratic taken from the point p = o + t d - base itself has c = f(t) (the side's
        // function there), b = f'(t) / 2 = n.d and a = f'' / 2, so with the exact t* within
        // et of t, |t* - t| <= |c| / (2 (|b| - |a| et)) (the mean value theorem).
        Bounded p[3], db[3], a[3];
        for (int i = 0; i < 3; ++i) {
            db[i] = Bounded{d[i], ctx.directionError};
            a[i] = Bounded{m_axis[i], kUnitRoundoff * std::fabs(m_axis[i])};
            p[i] = (Bounded{o[i], ctx.originError} - Bounded{m_base[i], kUnitRoundoff * std::fabs(m_base[i])}) +
                   exactly(t) * db[i];
        }
        const Coefficients q = side(dot(db, db), dot(db, a), dot(p, db), dot(p, a), dot(p, p));
        const double slope = std::fabs(q.b.value) - q.b.error - (std::fabs(q.a.value) + q.a.error) * et * (1 + 4 * kUnitRoundoff);
        if (slope > 0)
            et = std::min(et, roundBoundUp((std::fabs(q.c.value) + q.c.error) / (2 * slope) * (1 + 4 * kUnitRoundoff)));
    }
    const glm::dvec3 wDouble = ray.pointAtParameter(t) - m_base;
    Bounded w[3];
    for (int i = 0; i < 3; ++i) {
        const double magnitude = std::fabs(o[i]) + std::fabs(t) * std::fabs(d[i]) + std::fabs(m_base[i]);
        w[i] = Bounded{wDouble[i], roundBoundUp(ctx.originError + std::fabs(t) * ctx.directionError +
                                                et * (std::fabs(d[i]) + ctx.directionError) +
                                                4 * kUnitRoundoff * magnitude)};
    }
    Bounded enclosure[3];
    sideNormal(w, enclosure);
    const glm::dvec3 n = sideNormal(wDouble);
    double e = 0.0;
    for (int i = 0; i < 3; ++i) e = std::max(e, std::fabs(n[i] - enclosure[i].value) + enclosure[i].error);
    e = roundBoundUp(e);
    constexpr double kSqrt3 = 1.7320508075688774;
    const double shortest = squareRoot(glm::dot(n, n)) * (1 - 4 * kUnitRoundoff) - kSqrt3 * e * (1 + 4 * kUnitRoundoff);
    if (!(shortest > 0) || !std::isfinite(e)) return kNothingKnown;
    const double bound = roundBoundUp(2 * kSqrt3 * e / shortest * (1 + 4 * kUnitRoundoff)) + gamma(4);
    return std::min(bound, kNothingKnown);
}

Object3D& parseCappedQuadric(SceneParser& in, const char* endKeyword, const char* noun, CappedQuadricFactory make) {
    const Token keyword = in.tokens().next();
    const Material* material = in.currentMaterial(keyword);
    in.expectOpen(keyword);
    const Token baseKw = in.expectKeyword("base");
    const SceneVec3 base = in.parseVec3(baseKw);
    const Token endKw = in.expectKeyword(endKeyword);
    const SceneVec3 end = in.parseVec3(endKw);
    const Token radiusKw = in.expectKeyword("radius");
    const Token radiusToken = in.tokens().peek();
    const SceneNumber radius = in.parseNumber(radiusKw);
    if (!(radius.value > 0))
        in.fail(radiusToken, std::string(noun) + " radius must be positive, found " + describe(radiusToken));
    in.expectClose(keyword);
    try {
        in.scene().otherObjects.push_back(make(base, end, radius, material));
    } catch (const std::invalid_argument& e) {
        in.fail(endKw, e.what());
    }
    in.scene().backFacesPossible = true;
    return *in.scene().otherObjects.back();
}

}  // namespace rt
