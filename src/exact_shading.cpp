#include "raytracer/exact_shading.h"

#include <mpfr.h>

#include <algorithm>
#include <climits>
#include <optional>
#include <utility>

namespace rt {

using exact::Number;
using exact::Rational;
using exact::Tower;
using exact::Vec3;

ExactShadingModel::ExactShadingModel(const std::vector<DirectionalLight>& lightsIn, const Color& ambientLight,
                                     bool specularFixIn)
    : specularFix(specularFixIn) {
    for (const DirectionalLight& l : lightsIn) {
        Light light;
        for (int i = 0; i < 3; ++i) {
            light.direction[static_cast<size_t>(i)] = exact::toRational(l.direction[i]);
            light.color[static_cast<size_t>(i)] = exact::toRational(l.color[i]);
        }
        lights.push_back(std::move(light));
    }
    for (size_t j = 0; j < 3; ++j) ambient[j] = lightsIn.empty() ? Rational(1) : ambientLight.exact[j];
}

namespace {

// sqrt(radicand) as an element of field: a rational where it is one, else a new level.
Number squareRootOf(Tower& field, const Number& radicand) {
    if (exact::isRational(radicand))
        if (const auto root = exact::rationalSqrt(radicand[0])) return field.constant(*root);
    field.extend(radicand);
    Number r(size_t{1} << field.levels());
    r[size_t{1} << (field.levels() - 1)] = 1;
    return r;
}

Vec3 liftAll(const Tower& field, Vec3 v) {
    for (auto& c : v) c = field.lift(std::move(c));
    return v;
}

}  // namespace

ExactColor exactColor(const ExactShadingModel& model, const Material& material, const exact::ExactHit& hit,
                      const Vec3& normal) {
    ExactColor out;
    out.field = hit.field;
    out.exponent = material.exactExponent();
    out.integerExponent = material.integerExponent();
    Tower& G = out.field;
    const std::array<Rational, 3>& kd = material.diffuse().exact;
    const std::array<Rational, 3>& ks = material.specular().exact;
    const bool specular = sgn(ks[0]) != 0 || sgn(ks[1]) != 0 || sgn(ks[2]) != 0;
    std::array<Rational, 3> ambientPart;
    for (size_t j = 0; j < 3; ++j) ambientPart[j] = model.ambient[j] * kd[j];

    // Which lights shine on the face: N.L > 0 <=> n . dir < 0.
    struct Lit {
        size_t light;
        Number nd;         // n . dir
        Number length;     // |dir|
        Number diffuse;    // N.L
        Number nh, hh;     // n . H and H . H
        Number halfLength; // |H|
    };
    std::vector<Lit> lit;
    const Number nn = exact::dot(G, normal, normal);
    if (G.sign(nn) != 0) {
        for (size_t i = 0; i < model.lights.size(); ++i) {
            Number nd = exact::dot(G, normal, exact::constantVector(G, model.lights[i].direction.data()));
            if (G.sign(nd) < 0) lit.push_back(Lit{i, std::move(nd), {}, {}, {}, {}, {}});
        }
    }
    if (lit.empty()) {
        for (size_t j = 0; j < 3; ++j) out.algebraic[j] = G.constant(ambientPart[j]);
        return out;
    }
    // |n| and each |dir|, then N.L.
    Number normalLength = squareRootOf(G, nn);
    for (Lit& l : lit) {
        const auto& dir = model.lights[l.light].direction;
        l.length = squareRootOf(G, G.constant(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]));
    }
    normalLength = G.lift(std::move(normalLength));
    const Vec3 n = liftAll(G, normal);
    for (Lit& l : lit) {
        l.length = G.lift(std::move(l.length));
        l.nd = G.lift(std::move(l.nd));
        l.diffuse = G.scale(G.mul(l.nd, G.inverse(G.mul(normalLength, l.length))), Rational(-1));
    }
    // H = L + V and |H|: N.H = (n . H) / (|n| |H|).
    std::vector<Lit*> shining;  // with a highlight
    if (specular) {
        for (Lit& l : lit) {
            const auto& dir = model.lights[l.light].direction;
            const Number inverseLength = G.inverse(l.length);
            Vec3 half;
            for (int i = 0; i < 3; ++i)
                half[static_cast<size_t>(i)] = G.sub(G.scale(inverseLength, -dir[static_cast<size_t>(i)]),
                                                     G.lift(hit.direction[static_cast<size_t>(i)]));
            l.hh = exact::dot(G, half, half);
            if (G.sign(l.hh) == 0) continue;  // L = -V: no half vector, no highlight
            l.nh = exact::dot(G, n, half);
            if (G.sign(l.nh) <= 0) continue;
            shining.push_back(&l);
        }
        for (Lit* l : shining) l->halfLength = squareRootOf(G, l->hh);
    }
    normalLength = G.lift(std::move(normalLength));
    for (size_t j = 0; j < 3; ++j) out.algebraic[j] = G.constant(ambientPart[j]);
    for (Lit& l : lit) {
        l.diffuse = G.lift(std::move(l.diffuse));
        const auto& color = model.lights[l.light].color;
        for (size_t j = 0; j < 3; ++j)
            if (sgn(color[j]) != 0 && sgn(kd[j]) != 0)
                out.algebraic[j] = G.add(out.algebraic[j], G.scale(l.diffuse, color[j] * kd[j]));
    }
    for (Lit* l : shining) {
        ExactColor::Power p;
        p.x = G.mul(G.lift(l->nh), G.inverse(G.mul(normalLength, G.lift(l->halfLength))));
        p.weight = model.specularFix ? l->diffuse : G.constant(1);
        const auto& color = model.lights[l->light].color;
        for (size_t j = 0; j < 3; ++j) p.coefficient[j] = color[j] * ks[j];
        out.powers.push_back(std::move(p));
    }
    return out;
}

namespace {

// A closed interval [lo, hi] of MPFR numbers at one precision, each end rounded outward: the
// exact value it stands for lies inside.
class Interval {
public:
    explicit Interval(mpfr_prec_t precision) {
        mpfr_init2(m_lo, precision);
        mpfr_init2(m_hi, precision);
        mpfr_set_zero(m_lo, 1);
        mpfr_set_zero(m_hi, 1);
    }
    Interval(const Interval& o) {
        mpfr_init2(m_lo, mpfr_get_prec(o.m_lo));
        mpfr_init2(m_hi, mpfr_get_prec(o.m_hi));
        mpfr_set(m_lo, o.m_lo, MPFR_RNDD);
        mpfr_set(m_hi, o.m_hi, MPFR_RNDU);
    }
    Interval& operator=(const Interval& o) {
        if (this != &o) {
            mpfr_set_prec(m_lo, mpfr_get_prec(o.m_lo));
            mpfr_set_prec(m_hi, mpfr_get_prec(o.m_hi));
            mpfr_set(m_lo, o.m_lo, MPFR_RNDD);
            mpfr_set(m_hi, o.m_hi, MPFR_RNDU);
        }
        return *this;
    }
    ~Interval() {
        mpfr_clear(m_lo);
        mpfr_clear(m_hi);
    }

    static Interval of(const Rational& q, mpfr_prec_t precision) {
        Interval r(precision);
        mpfr_set_q(r.m_lo, q.get_mpq_t(), MPFR_RNDD);
        mpfr_set_q(r.m_hi, q.get_mpq_t(), MPFR_RNDU);
        return r;
    }

    Interval operator+(const Interval& o) const {
        Interval r(precision());
        mpfr_add(r.m_lo, m_lo, o.m_lo, MPFR_RNDD);
        mpfr_add(r.m_hi, m_hi, o.m_hi, MPFR_RNDU);
        return r;
    }
    Interval operator*(const Interval& o) const {
        // The extremes of the four corner products, each rounded outward.
        Interval r(precision());
        mpfr_t p;
        mpfr_init2(p, precision());
        bool first = true;
        for (const auto* a : {&m_lo, &m_hi})
            for (const auto* b : {&o.m_lo, &o.m_hi}) {
                mpfr_mul(p, *a, *b, MPFR_RNDD);
                if (first || mpfr_less_p(p, r.m_lo)) mpfr_set(r.m_lo, p, MPFR_RNDD);
                mpfr_mul(p, *a, *b, MPFR_RNDU);
                if (first || mpfr_greater_p(p, r.m_hi)) mpfr_set(r.m_hi, p, MPFR_RNDU);
                first = false;
            }
        mpfr_clear(p);
        return r;
    }
    // sqrt of an interval whose exact value is >= 0 (its lower end may dip below by rounding).
    Interval sqrt() const {
        Interval r(precision());
        if (mpfr_sgn(m_lo) <= 0)
            mpfr_set_zero(r.m_lo, 1);
        else
            mpfr_sqrt(r.m_lo, m_lo, MPFR_RNDD);
        if (mpfr_sgn(m_hi) <= 0)
            mpfr_set_zero(r.m_hi, 1);
        else
            mpfr_sqrt(r.m_hi, m_hi, MPFR_RNDU);
        return r;
    }
    // x^e for x > 0 and e > 0 given as an interval too: x^e is monotone in x and in e, so its
    // extremes are at the corners.
    Interval pow(const Interval& e) const {
        Interval r(precision());
        mpfr_t p, x;
        mpfr_init2(p, precision());
        mpfr_init2(x, precision());
        bool first = true;
        for (const auto* a : {&m_lo, &m_hi})
            for (const auto* b : {&e.m_lo, &e.m_hi}) {
                if (mpfr_sgn(*a) <= 0)
                    mpfr_set_zero(x, 1);
                else
                    mpfr_set(x, *a, MPFR_RNDN);
                mpfr_pow(p, x, *b, MPFR_RNDD);
                if (first || mpfr_less_p(p, r.m_lo)) mpfr_set(r.m_lo, p, MPFR_RNDD);
                mpfr_pow(p, x, *b, MPFR_RNDU);
                if (first || mpfr_greater_p(p, r.m_hi)) mpfr_set(r.m_hi, p, MPFR_RNDU);
                first = false;
            }
        mpfr_clear(p);
        mpfr_clear(x);
        return r;
    }

    // +1 or -1 if the interval lies on one side of 0, else 0.
    int certainSign() const {
        if (mpfr_sgn(m_lo) > 0) return 1;
        if (mpfr_sgn(m_hi) < 0) return -1;
        return 0;
    }
    // The sign of the midpoint (the best guess when the interval straddles 0).
    int midpointSign() const {
        mpfr_t m;
        mpfr_init2(m, precision() + 1);
        mpfr_add(m, m_lo, m_hi, MPFR_RNDN);  // exact at one more bit
        const int s = mpfr_sgn(m);
        mpfr_clear(m);
        return s;
    }

private:
    mpfr_prec_t precision() const { return mpfr_get_prec(m_lo); }
    mpfr_t m_lo, m_hi;
};

// Encloses elements of a tower at one precision (each level's square root once).
class Enclosure {
public:
    Enclosure(const Tower& field, mpfr_prec_t precision) : m_field(field), m_precision(precision) {
        for (int k = 0; k < field.levels(); ++k) m_roots.push_back(at(k, field.radicand(k).data()).sqrt());
    }
    Interval operator()(const Number& a) const { return at(m_field.levels(), a.data()); }
    mpfr_prec_t precision() const { return m_precision; }

private:
    Interval at(int level, const Rational* a) const {
        if (level == 0) return Interval::of(a[0], m_precision);
        const size_t half = size_t{1} << (level - 1);
        const Interval lo = at(level - 1, a);
        bool hiZero = true;
        for (size_t i = 0; i < half; ++i) hiZero = hiZero && sgn(a[half + i]) == 0;
        if (hiZero) return lo;
        return lo + at(level - 1, a + half) * m_roots[static_cast<size_t>(level - 1)];
    }

    const Tower& m_field;
    mpfr_prec_t m_precision;
    std::vector<Interval> m_roots;
};

Number power(const Tower& field, Number x, unsigned long e) {
    Number result = field.constant(1);
    while (e > 0) {
        if (e & 1) result = field.mul(result, x);
        e >>= 1;
        if (e > 0) x = field.mul(x, x);
    }
    return result;
}

}  // namespace

int signOfChannel(const ExactColor& color, int channel, const Number& alpha, const Number& beta) {
    const Tower& G = color.field;
    const size_t j = static_cast<size_t>(channel);
    bool anyPower = false;
    for (const auto& p : color.powers) anyPower = anyPower || sgn(p.coefficient[j]) != 0;
    if (!anyPower || G.sign(beta) == 0) return G.sign(alpha);

    // The Ziv loop: enclosures at rising precision until one excludes 0.
    std::optional<Interval> last;
    for (mpfr_prec_t precision = 128; precision <= kMaxPrecisionBits; precision *= 2) {
        const Enclosure enclose(G, precision);
        const Interval e = Interval::of(color.exponent, precision);
        Interval sum = Interval::of(Rational(0), precision);
        for (const auto& p : color.powers) {
            if (sgn(p.coefficient[j]) == 0) continue;
            sum = sum + Interval::of(p.coefficient[j], precision) * enclose(p.weight) * enclose(p.x).pow(e);
        }
        const Interval value = enclose(alpha) + enclose(beta) * sum;
        const int s = value.certainSign();
        if (s != 0) return s;
        last = value;
    }
    // Within 2^-kMaxPrecisionBits of 0 (or exactly 0). An integer exponent, and powers of
    // exactly 1 for any exponent, are algebraic: exact. Else the nearer side at that precision.
    const bool integer = color.integerExponent && color.exponent.get_num().fits_ulong_p();
    bool allOne = true;
    for (const auto& p : color.powers)
        if (sgn(p.coefficient[j]) != 0) allOne = allOne && G.sign(G.sub(p.x, G.constant(1))) == 0;
    if (!integer && !allOne) return last->midpointSign();
    Number sum = G.constant(0);
    for (const auto& p : color.powers) {
        if (sgn(p.coefficient[j]) == 0) continue;
        const Number xe = integer ? power(G, p.x, color.exponent.get_num().get_ui()) : G.constant(1);
        sum = G.add(sum, G.scale(G.mul(p.weight, xe), p.coefficient[j]));
    }
    return G.sign(G.add(alpha, G.mul(beta, sum)));
}

Rational byteBoundary(int m) {
    Rational q(m, 255);
    q.canonicalize();
    return q;
}

uint8_t exactColorByte(const ExactColor& color, int channel, int lo, int hi) {
    const Tower& G = color.field;
    const Number one = G.constant(1);
    const Number& c = color.algebraic[static_cast<size_t>(channel)];
    return static_cast<uint8_t>(largestSatisfying(lo, hi, [&](int m) {
        if (m <= 0) return true;
        return signOfChannel(color, channel, G.sub(c, G.constant(byteBoundary(m))), one) >= 0;
    }));
}

}  // namespace rt
