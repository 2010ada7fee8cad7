// DepthOrigin: the exact depth a plane grid measures t from, and the rounded offsets of
// rationals from it; roundedInField, an element of a camera's field rounded with its error.
// Every bound is checked by exact sign computations in the field Q(sqrt(R)).
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "raytracer/depth_origin.h"
#include "raytracer/exact.h"

namespace rt {
namespace {

using exact::Number;
using exact::Rational;
using exact::Tower;

// Whether x lies in [b.value - b.error, b.value + b.error] for x = a + c sqrt(R), exactly.
bool contains(Bounded b, const Rational& a, const Rational& c, const Rational& radicand) {
    Tower field;
    field.extend(Number{radicand});
    auto signOf = [&](const Rational& shift) { return field.sign(Number{a - shift, c}); };
    return signOf(Rational(b.value) - Rational(b.error)) >= 0 && signOf(Rational(b.value) + Rational(b.error)) <= 0;
}

Rational dec(const char* text) { return Rational(text); }

TEST(DepthOrigin, OffsetsOfRationalsAreBoundedRelativeToThemselves) {
    // t0 = s sqrt(R) for irrational roots, magnitudes from 1 to 10^99, and q from far off to
    // within 10^-150 of t0 (the rational rounding of t0 to 200 digits).
    std::mt19937_64 rng(9);
    for (int i = 0; i < 60; ++i) {
        const Rational radicand(static_cast<long>(2 + rng() % 50));
        if (exact::rationalSqrt(radicand)) continue;
        mpz_class big;
        mpz_ui_pow_ui(big.get_mpz_t(), 10, static_cast<unsigned long>(rng() % 100));
        const Rational s = Rational(static_cast<long>(rng() % 1000) + 1, 7) * Rational(big);
        const DepthOrigin origin(s, radicand);
        EXPECT_TRUE(contains(origin.approx(), 0, s, radicand));
        // q: t0 to some digits, plus a small rational nudge.
        mpf_class t0(0, 2000);
        mpf_sqrt(t0.get_mpf_t(), mpf_class(radicand, 2000).get_mpf_t());
        t0 *= mpf_class(s, 2000);
        const int digits = static_cast<int>(rng() % 250);
        mpf_class scaled = t0;
        mpz_class p10;
        mpz_ui_pow_ui(p10.get_mpz_t(), 10, static_cast<unsigned long>(digits));
        scaled *= mpf_class(p10, 2000);
        const mpz_class whole(scaled);
        const Rational q = Rational(whole, p10) + Rational(static_cast<long>(rng() % 5) - 2, 3);
        const Bounded offset = origin.offsetOf(q);
        // q - t0 = q + (-s) sqrt(R)
        EXPECT_TRUE(contains(offset, q, -s, radicand)) << i;
        // Relative to the offset itself: a bound of t0's size would be useless.
        EXPECT_LE(offset.error, 1e-15 * std::fabs(offset.value) + 1e-290) << i;
    }
}

TEST(DepthOrigin, RationalRootsAreExact) {
    const DepthOrigin origin(dec("1000000000000000000000000000001/10"), Rational(9));
    // t0 = 3 s = 3 10^29 + 0.3
    const Bounded offset = origin.offsetOf(dec("300000000000000000000000000003/1"));
    EXPECT_NEAR(offset.value, 2.7, 1e-15);
    EXPECT_LE(offset.error, 1e-15);
    EXPECT_TRUE(contains(offset, dec("300000000000000000000000000003/1"), dec("-1000000000000000000000000000001/10"), Rational(9)));
    EXPECT_TRUE(contains(origin.offsetOf(Rational(0)), 0, dec("-1000000000000000000000000000001/10"), Rational(9)));
    EXPECT_THROW(DepthOrigin(Rational(1), Rational(0)), std::invalid_argument);
}

TEST(DepthOrigin, RoundedInFieldBoundsEachElement) {
    Tower field;
    field.extend(Number{Rational(3)});
    field.extend(Number{Rational(2, 3)});
    // a + b sqrt(3) + c sqrt(2/3) + d sqrt(2): each coefficient alone, so the exact check in
    // one quadratic extension applies (sqrt(3) sqrt(2/3) = sqrt(2)).
    const struct {
        int index;
        Rational radicand;
    } bases[] = {{1, Rational(3)}, {2, Rational(2, 3)}, {3, Rational(2)}};
    for (const auto& basis : bases) {
        Number a(4);
        a[static_cast<size_t>(basis.index)] = dec("123456789123456789123/1000");
        const auto b = roundedInField(field, a);
        ASSERT_TRUE(b.has_value());
        EXPECT_TRUE(contains(*b, 0, a[static_cast<size_t>(basis.index)], basis.radicand)) << basis.index;
        EXPECT_LE(b->error, 1e-14 * std::fabs(b->value));
    }
    Tower irrationalRadicand;
    irrationalRadicand.extend(Number{Rational(2)});
    irrationalRadicand.extend(Number{Rational(1), Rational(1)});  // sqrt(1 + sqrt(2))
    EXPECT_FALSE(roundedInField(irrationalRadicand, Number{0, 0, 1, 0}).has_value());
}

}  // namespace
}  // namespace rt
