#include "raytracer/exact.h"
#include "raytracer/robust.h"

#include <algorithm>
#include <cassert>
#include <limits>
#include <mpfr.h>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace rt::exact {

Rational toRational(const ExactValue& value) {
    switch (value.kind()) {
        case ExactValue::Kind::Binary:
            // Only infinities and NaN stay binary: they have no exact value.
            throw std::domain_error("an infinite or NaN number has no exact value");
        case ExactValue::Kind::Decimal:
        case ExactValue::Kind::LongDecimal: {
            mpz_class significand;
            if (value.kind() == ExactValue::Kind::Decimal) {
                static_assert(sizeof(long) >= sizeof(value.significand()), "mpz_set_si takes a long");
                mpz_set_si(significand.get_mpz_t(), static_cast<long>(value.significand()));
            } else {
                significand = mpz_class(value.longDigits());
            }
            const int32_t e = value.exponent();
            if (e == 0) return Rational(significand);
            mpz_class power;
            mpz_ui_pow_ui(power.get_mpz_t(), 10, static_cast<unsigned long>(e < 0 ? -e : e));
            Rational q = e < 0 ? Rational(significand, power) : Rational(significand * power);
            q.canonicalize();
            return q;
        }
    }
    throw std::logic_error("unknown ExactValue kind");
}

Rational toRational(const SceneNumber& number) { return toRational(number.exact); }

namespace {

bool allZero(const Rational* a, size_t n) {
    for (size_t i = 0; i < n; ++i)
        if (sgn(a[i]) != 0) return false;
    return true;
}

}  // namespace

bool isRational(const Number& a) { return a.empty() || allZero(a.data() + 1, a.size() - 1); }

std::optional<Rational> rationalSqrt(const Rational& q) {
    if (sgn(q) < 0 || !mpz_perfect_square_p(q.get_num_mpz_t()) || !mpz_perfect_square_p(q.get_den_mpz_t()))
        return std::nullopt;
    Rational root;
    mpz_sqrt(root.get_num_mpz_t(), q.get_num_mpz_t());
    mpz_sqrt(root.get_den_mpz_t(), q.get_den_mpz_t());
    return root;  // canonical already: the roots of coprime squares are coprime
}

void Tower::extend(Number radicand) {
    radicand = lift(std::move(radicand));
    Level level;
    level.isZero = sign(radicand) == 0;
    level.isRational = isRational(radicand);
    if (level.isRational) level.rationalRoot = rationalSqrt(radicand[0]);
    m_levels.push_back(std::move(level));
    m_radicands.push_back(std::move(radicand));
}

Number Tower::lift(Number a) const {
    a.resize(size_t{1} << m_radicands.size());
    return a;
}

Number Tower::add(const Number& a, const Number& b) const {
    Number r(a.size());
    for (size_t i = 0; i < a.size(); ++i) r[i] = a[i] + b[i];
    return r;
}

Number Tower::sub(const Number& a, const Number& b) const {
    Number r(a.size());
    for (size_t i = 0; i < a.size(); ++i) r[i] = a[i] - b[i];
    return r;
}

Number Tower::scale(const Number& a, const Rational& q) const {
    Number r(a.size());
    for (size_t i = 0; i < a.size(); ++i) r[i] = a[i] * q;
    return r;
}

Number Tower::mul(const Number& a, const Number& b) const {
    return mulAt(levels(), a.data(), b.data());
}

// (a + b sqrt(R)) (c + d sqrt(R)) = (ac + bd R) + (ad + bc) sqrt(R). The numbers met in
// practice are sparse (a ray's coordinates use two of K's four basis elements, a constant
// lifted to a high level one of 2^k), so zero halves are skipped: that is most of the work.
Number Tower::mulAt(int level, const Rational* a, const Rational* b) const {
    if (level == 0) return Number{a[0] * b[0]};
    const size_t half = size_t{1} << (level - 1);
    const Rational* aLo = a;
    const Rational* aHi = a + half;
    const Rational* bLo = b;
    const Rational* bHi = b + half;
    const bool aLoZero = allZero(aLo, half), aHiZero = allZero(aHi, half);
    const bool bLoZero = allZero(bLo, half), bHiZero = allZero(bHi, half);
    Number r(2 * half);
    auto accumulate = [&](size_t offset, const Number& part) {
        for (size_t i = 0; i < half; ++i) r[offset + i] += part[i];
    };
    if (!aLoZero && !bLoZero) accumulate(0, mulAt(level - 1, aLo, bLo));
    if (!aHiZero && !bHiZero && !m_levels[static_cast<size_t>(level - 1)].isZero) {
        const Number bd = mulAt(level - 1, aHi, bHi);
        const Number& radicand = m_radicands[static_cast<size_t>(level - 1)];
        if (m_levels[static_cast<size_t>(level - 1)].isRational) {
            for (size_t i = 0; i < half; ++i) r[i] += bd[i] * radicand[0];
        } else {
            accumulate(0, mulAt(level - 1, bd.data(), radicand.data()));
        }
    }
    if (!aLoZero && !bHiZero) accumulate(half, mulAt(level - 1, aLo, bHi));
    if (!aHiZero && !bLoZero) accumulate(half, mulAt(level - 1, aHi, bLo));
    return r;
}

Number Tower::inverse(const Number& a) const {
    if (sign(a) == 0) throw std::domain_error("exact: division by zero");
    return inverseAt(levels(), a.data());
}

// 1 / (lo + hi sqrt(R)) = (lo - hi sqrt(R)) / (lo^2 - hi^2 R), the norm one level down. Where
// sqrt(R) is rational (or R is 0) the element is one of the level below, whose inverse it is:
// its norm may vanish although it does not.
Number Tower::inverseAt(int level, const Rational* a) const {
    if (level == 0) return Number{1 / a[0]};
    const size_t half = size_t{1} << (level - 1);
    const Level& top = m_levels[static_cast<size_t>(level - 1)];
    const Rational* lo = a;
    const Rational* hi = a + half;
    Number r(2 * half);
    if (top.isZero || top.rationalRoot || allZero(hi, half)) {
        Number folded(lo, lo + half);
        if (top.rationalRoot)
            for (size_t i = 0; i < half; ++i) folded[i] += hi[i] * *top.rationalRoot;
        const Number inv = inverseAt(level - 1, folded.data());
        std::copy(inv.begin(), inv.end(), r.begin());
        return r;
    }
    Number norm = mulAt(level - 1, lo, lo);
    const Number hi2 = mulAt(level - 1, hi, hi);
    const Number hi2R = mulAt(level - 1, hi2.data(), m_radicands[static_cast<size_t>(level - 1)].data());
    for (size_t i = 0; i < half; ++i) norm[i] -= hi2R[i];
    if (signAt(level - 1, norm.data()) == 0) {
        // sqrt(R) lies in the level below after all (R = 8 over sqrt(2), say): then
        // sqrt(R) = lo / hi, and a = 2 lo, the other choice of sign being a = 0.
        Number twice(lo, lo + half);
        for (auto& c : twice) c *= 2;
        const Number inv = inverseAt(level - 1, twice.data());
        std::copy(inv.begin(), inv.end(), r.begin());
        return r;
    }
    const Number invNorm = inverseAt(level - 1, norm.data());
    const Number newLo = mulAt(level - 1, lo, invNorm.data());
    const Number newHi = mulAt(level - 1, hi, invNorm.data());
    for (size_t i = 0; i < half; ++i) {
        r[i] = newLo[i];
        r[half + i] = -newHi[i];
    }
    return r;
}

double Tower::approximate(const Number& a) const { return approximateAt(levels(), a.data()).get_d(); }

mpf_class Tower::approximateAt(int level, const Rational* a) const {
    if (level == 0) return mpf_class(a[0], 256);
    const size_t half = size_t{1} << (level - 1);
    const mpf_class lo = approximateAt(level - 1, a);
    if (allZero(a + half, half) || m_levels[static_cast<size_t>(level - 1)].isZero) return lo;
    mpf_class radicand = approximateAt(level - 1, m_radicands[static_cast<size_t>(level - 1)].data());
    if (radicand < 0) radicand = 0;  // a rounding of an exact 0
    return mpf_class(lo + approximateAt(level - 1, a + half) * mpf_class(sqrt(radicand), 256), 256);
}

int Tower::sign(const Number& a) const { return signAt(levels(), a.data()); }

int Tower::signAt(int level, const Rational* a) const {
    if (level == 0) return sgn(a[0]);
    const size_t half = size_t{1} << (level - 1);
    const Level& top = m_levels[static_cast<size_t>(level - 1)];
    const Rational* lo = a;
    const Rational* hi = a + half;
    if (top.isZero || allZero(hi, half)) return signAt(level - 1, lo);
    if (top.rationalRoot) {
        // sqrt(R) is the rational s: lo + hi s is an element of the level below.
        Number folded(lo, lo + half);
        for (size_t i = 0; i < half; ++i) folded[i] += hi[i] * *top.rationalRoot;
        return signAt(level - 1, folded.data());
    }
    const int sLo = signAt(level - 1, lo);
    const int sHi = signAt(level - 1, hi);
    if (sHi == 0) return sLo;
    if (sLo == 0 || sLo == sHi) return sLo == 0 ? sHi : sLo;
    // Opposite signs: |lo| vs |hi| sqrt(R) decides, i.e. the sign of lo^2 - hi^2 R.
    Number lo2 = mulAt(level - 1, lo, lo);
    const Number hi2 = mulAt(level - 1, hi, hi);
    const Number& radicand = m_radicands[static_cast<size_t>(level - 1)];
    if (top.isRational) {
        for (size_t i = 0; i < half; ++i) lo2[i] -= hi2[i] * radicand[0];
    } else {
        const Number hi2R = mulAt(level - 1, hi2.data(), radicand.data());
        for (size_t i = 0; i < half; ++i) lo2[i] -= hi2R[i];
    }
    return sLo * signAt(level - 1, lo2.data());
}

Number PlaneFrame::Axis::dot(const Tower& field, const std::array<Rational, 3>& w) const {
    Rational sum;
    for (int i = 0; i < 3; ++i)  // an axis-aligned camera's axes are two-thirds zeros
        if (sgn(w[i]) != 0 && sgn(rational[i]) != 0) sum += w[i] * rational[i];
    return field.scale(root, sum);
}

ExactRay::ExactRay(Tower fieldIn, Vec3 origin, Vec3 direction)
    : field(std::move(fieldIn)), m_spaceBuilt(true), m_origin(std::move(origin)), m_direction(std::move(direction)) {}

ExactRay::ExactRay(Tower fieldIn, const PlaneFrame& frame, Rational uIn, Rational vIn)
    : field(std::move(fieldIn)), plane(&frame), u(std::move(uIn)), v(std::move(vIn)) {}

const Vec3& ExactRay::origin() const {
    if (!m_spaceBuilt) buildSpace();
    return m_origin;
}

const Vec3& ExactRay::direction() const {
    if (!m_spaceBuilt) buildSpace();
    return m_direction;
}

void ExactRay::buildSpace() const {
    for (int i = 0; i < 3; ++i) {
        if (plane) {
            m_origin[i] = field.add(field.add(field.constant(plane->center[i]), field.scale(plane->axisU.coordinate(field, i), u)),
                                    field.scale(plane->axisV.coordinate(field, i), v));
            m_direction[i] = plane->direction.coordinate(field, i);
        } else {
            m_origin[i] = field.constant(0);
            m_direction[i] = field.constant(0);
        }
    }
    m_spaceBuilt = true;
}

namespace {

// Builds the tower of ray.field extended by the radicands of the depths, and evaluates
// sum_k (base_k + rootSign_k sqrt(radicand_k)) * weight_k + constant, returning its sign.
int signOfCombination(const ExactRay& ray, const Depth* depths[], const int weights[], int n,
                      const Rational& constant) {
    Tower field = ray.field;
    const int baseLevels = field.levels();
    for (int k = 0; k < n; ++k) field.extend(depths[k]->radicand);
    Number sum = field.constant(constant);
    for (int k = 0; k < n; ++k) {
        sum = field.add(sum, field.scale(field.lift(depths[k]->base), Rational(weights[k])));
        // sqrt(radicand_k) is the basis element of level baseLevels + k.
        Number root(size_t{1} << field.levels());
        root[size_t{1} << (baseLevels + k)] = Rational(depths[k]->rootSign * weights[k]);
        sum = field.add(sum, root);
    }
    return field.sign(sum);
}

}  // namespace

int compare(const ExactRay& ray, const Depth& a, const Depth& b) {
    const Depth* depths[] = {&a, &b};
    const int weights[] = {1, -1};
    return signOfCombination(ray, depths, weights, 2, Rational(0));
}

int compare(const ExactRay& ray, const Depth& a, const Rational& q) {
    const Depth* depths[] = {&a};
    const int weights[] = {1};
    return signOfCombination(ray, depths, weights, 1, Rational(-q));
}

double approximate(const ExactRay& ray, const Depth& a) {
    const double base = ray.field.approximate(a.base);
    if (a.rootSign == 0) return base;
    const double radicand = std::max(0.0, ray.field.approximate(a.radicand));
    return base + a.rootSign * std::sqrt(radicand);
}

// The interval is checked exactly (two signs) and widened until it holds x.
double approximateWithin(const Tower& K, const Number& x, double& error) {
    const double v = K.approximate(x);
    error = 4 * kUnitRoundoff * std::fabs(v) + kUnderflowSlack;  // truncation to double: 2u
    if (!std::isfinite(v) || isRational(x)) return v;
    for (int attempt = 0; attempt < 40; ++attempt, error *= 0x1p32) {
        const Rational lo = Rational(v) - Rational(error);
        const Rational hi = Rational(v) + Rational(error);
        if (K.sign(K.sub(x, K.constant(lo))) >= 0 && K.sign(K.sub(x, K.constant(hi))) <= 0) return v;
    }
    error = std::numeric_limits<double>::infinity();
    return v;
}

bool atOrAfter(const ExactRay& ray, const Depth& t, float tmin) {
    if (tmin == -std::numeric_limits<float>::infinity()) return true;
    Rational q;
    mpq_set_d(q.get_mpq_t(), static_cast<double>(tmin));
    return compare(ray, t, q) >= 0;
}

double nearestDouble(const Rational& q) {
    mpfr_t x;
    mpfr_init2(x, 53);
    mpfr_set_q(x, q.get_mpq_t(), MPFR_RNDN);
    const double d = mpfr_get_d(x, MPFR_RNDN);
    mpfr_clear(x);
    return d;
}

std::array<double, 3> unitVector(const Rational* v, double* maxError) {
    const mpf_class length(sqrt(mpf_class(v[0] * v[0] + v[1] * v[1] + v[2] * v[2], 512)), 512);
    std::array<double, 3> unit{};
    double error = 0.0;
    for (int i = 0; i < 3; ++i) {
        const mpf_class exactCoordinate(mpf_class(v[i], 512) / length, 512);
        unit[static_cast<size_t>(i)] = exactCoordinate.get_d();
        if (maxError)
            error = std::max(error, std::fabs(mpf_class(mpf_class(unit[static_cast<size_t>(i)], 512) - exactCoordinate).get_d()));
    }
    if (maxError) *maxError = error;
    return unit;
}

}  // namespace rt::exact
