// robust.h: every bound a Bounded operation reports must hold against exact rational
// arithmetic. Randomised the pbrt-v4 way: one generator seeded per iteration, the seed in the
// failure message, magnitudes from 1e-8 to 1e8.
#include <gtest/gtest.h>

#include <gmpxx.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "raytracer/robust.h"

namespace rt {
namespace {

using Rational = mpq_class;

Rational exactOf(double d) {
    Rational q;
    mpq_set_d(q.get_mpq_t(), d);
    return q;
}

// A double and the exact value it stands for: |value - exact| <= error by construction.
struct Sample {
    Bounded b;
    Rational exact;
};

double randomMagnitude(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> exponent(-8.0, 8.0);
    std::uniform_real_distribution<double> mantissa(1.0, 10.0);
    return mantissa(rng) * std::pow(10.0, std::floor(exponent(rng)));
}

Sample randomSample(std::mt19937_64& rng) {
    const double sign = std::bernoulli_distribution(0.5)(rng) ? -1.0 : 1.0;
    const double value = sign * randomMagnitude(rng);
    // No error, a rounding-sized one, or a large one.
    double error = 0.0;
    switch (std::uniform_int_distribution<int>(0, 3)(rng)) {
        case 0: error = 0.0; break;
        case 1: error = std::fabs(value) * 0x1p-52; break;
        case 2: error = std::fabs(value) * std::ldexp(1.0, -std::uniform_int_distribution<int>(1, 40)(rng)); break;
        case 3: error = randomMagnitude(rng); break;
    }
    // The exact value anywhere in [value - error, value + error], its ends included.
    constexpr int64_t kSteps = 1 << 20;
    int64_t k = std::uniform_int_distribution<int64_t>(-kSteps, kSteps)(rng);
    const int end = std::uniform_int_distribution<int>(0, 9)(rng);
    if (end == 0) k = -kSteps;
    if (end == 1) k = kSteps;
    const Rational exact = exactOf(value) + exactOf(error) * Rational(k, kSteps);
    return {{value, error}, exact};
}

::testing::AssertionResult holds(const Bounded& b, const Rational& exact) {
    Rational diff = exactOf(b.value) - exact;
    if (diff < 0) diff = -diff;
    if (diff <= exactOf(b.error)) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "value " << b.value << " error " << b.error << " but |value - exact| = "
           << diff.get_d();
}

constexpr int kIterations = 20000;

TEST(Bounded, SumBoundHolds) {
    for (int i = 0; i < kIterations; ++i) {
        std::mt19937_64 rng(i);
        const Sample a = randomSample(rng), b = randomSample(rng);
        ASSERT_TRUE(holds(a.b + b.b, a.exact + b.exact)) << "seed " << i;
    }
}

TEST(Bounded, DifferenceBoundHolds) {
    for (int i = 0; i < kIterations; ++i) {
        std::mt19937_64 rng(i);
        const Sample a = randomSample(rng), b = randomSample(rng);
        ASSERT_TRUE(holds(a.b - b.b, a.exact - b.exact)) << "seed " << i;
        ASSERT_TRUE(holds(-a.b, -a.exact)) << "seed " << i;
    }
}

TEST(Bounded, ProductBoundHolds) {
    for (int i = 0; i < kIterations; ++i) {
        std::mt19937_64 rng(i);
        const Sample a = randomSample(rng), b = randomSample(rng);
        ASSERT_TRUE(holds(a.b * b.b, a.exact * b.exact)) << "seed " << i;
    }
}

// A sphere-discriminant-shaped expression: r^2 - (f.f - b^2), cancellation included.
TEST(Bounded, ComposedExpressionBoundHolds) {
    for (int i = 0; i < kIterations / 4; ++i) {
        std::mt19937_64 rng(i);
        Sample s[5];
        for (Sample& x : s) x = randomSample(rng);
        // Make f and b nearly equal half the time, so the difference cancels.
        if (i % 2 == 0) s[2] = {{s[1].b.value, s[1].b.error}, s[1].exact};
        const Bounded r = s[0].b * s[0].b - (s[1].b * s[1].b - s[2].b * s[2].b) + s[3].b * s[4].b;
        const Rational exact = s[0].exact * s[0].exact - (s[1].exact * s[1].exact - s[2].exact * s[2].exact) +
                               s[3].exact * s[4].exact;
        ASSERT_TRUE(holds(r, exact)) << "seed " << i;
    }
}

// Gradual underflow: the product of two 1e-200s is below every double; the slack covers it.
TEST(Bounded, ProductThatUnderflowsStillBounded) {
    const Bounded a = exactly(1e-200), b = exactly(3e-200);
    const Bounded p = a * b;
    EXPECT_EQ(p.value, 0.0);
    EXPECT_TRUE(holds(p, exactOf(1e-200) * exactOf(3e-200)));
    const Bounded tiny = exactly(0x1p-1074) * exactly(0.75);  // rounds to a subnormal
    EXPECT_TRUE(holds(tiny, exactOf(0x1p-1074) * Rational(3, 4)));
}

// |s - sqrt(x)| <= e  <=>  max(0, s - e)^2 <= x <= (s + e)^2  (for x >= 0).
::testing::AssertionResult sqrtHolds(const Bounded& s, const Rational& x) {
    Rational lo = exactOf(s.value) - exactOf(s.error);
    if (lo < 0) lo = 0;
    const Rational hi = exactOf(s.value) + exactOf(s.error);
    if (lo * lo <= x && x <= hi * hi) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "sqrt " << s.value << " error " << s.error
                                         << " does not bound sqrt(" << x.get_d() << ")";
}

TEST(Bounded, SqrtBoundHolds) {
    for (int i = 0; i < kIterations; ++i) {
        std::mt19937_64 rng(i);
        Sample a = randomSample(rng);
        // The caller promises the exact value is >= 0: fold it over.
        a.b.value = std::fabs(a.b.value);
        if (a.exact < 0) a.exact = -a.exact;
        if (exactOf(a.b.value) - a.exact > exactOf(a.b.error) ||
            a.exact - exactOf(a.b.value) > exactOf(a.b.error))
            continue;  // folding moved it out of the interval
        ASSERT_TRUE(sqrtHolds(sqrtOfNonNegative(a.b), a.exact)) << "seed " << i;
    }
}

// A negative computed value whose exact counterpart is in [0, value + error].
TEST(Bounded, SqrtOfNegativeComputedValue) {
    for (int i = 0; i < kIterations; ++i) {
        std::mt19937_64 rng(i);
        const double value = -randomMagnitude(rng);
        const double error = std::fabs(value) * (1 + std::uniform_real_distribution<double>(0, 4)(rng));
        const Rational top = exactOf(value) + exactOf(error);
        for (const Rational& exact : {Rational(0), top, Rational(top / 2)}) {
            const Bounded s = sqrtOfNonNegative({value, error});
            EXPECT_EQ(s.value, 0.0);
            ASSERT_TRUE(sqrtHolds(s, exact)) << "seed " << i;
        }
    }
}

TEST(Bounded, SqrtOfExactSquares) {
    const Bounded s = sqrtOfNonNegative(exactly(16.0));
    EXPECT_EQ(s.value, 4.0);
    EXPECT_TRUE(sqrtHolds(s, Rational(16)));
    EXPECT_LE(s.error, 4.0 * 0x1p-52);
    const Bounded zero = sqrtOfNonNegative(exactly(0.0));
    EXPECT_EQ(zero.value, 0.0);
    EXPECT_EQ(zero.error, roundBoundUp(0.0));
    EXPECT_TRUE(sqrtHolds(zero, Rational(0)));
}

TEST(Gamma, MatchesItsDefinition) {
    EXPECT_EQ(gamma(0), 0.0);
    // gamma(1) = u / (1 - u) rounds to u (1 + 2^-52).
    EXPECT_EQ(gamma(1), 0x1.0000000000001p-53);
    for (int n = 1; n <= 1000; ++n) {
        const Rational u = exactOf(kUnitRoundoff);
        const Rational exact = n * u / (1 - n * u);
        // Within the one rounding of its division.
        Rational diff = exactOf(gamma(n)) - exact;
        if (diff < 0) diff = -diff;
        EXPECT_LE(diff, exact * u) << "n = " << n;
    }
}

// Higham's lemma 3.1: a product of n factors (1 + d_i), |d_i| <= u, is 1 + theta with
// |theta| <= gamma(n). The worst case is (1 + u)^n - 1.
TEST(Gamma, BoundsNRoundings) {
    const Rational u = exactOf(kUnitRoundoff);
    Rational power(1);
    for (int n = 1; n <= 64; ++n) {
        power *= 1 + u;
        EXPECT_LE(power - 1, exactOf(gamma(n))) << "n = " << n;
        Rational down(1);
        for (int k = 0; k < n; ++k) down *= 1 - u;
        EXPECT_LE(1 - down, exactOf(gamma(n))) << "n = " << n;
    }
}

TEST(Gamma, IsIncreasing) {
    for (int n = 1; n < 100; ++n) EXPECT_LT(gamma(n), gamma(n + 1)) << "n = " << n;
}

TEST(Bounded, RoundBoundUpNeverShrinks) {
    EXPECT_EQ(roundBoundUp(0.0), kUnderflowSlack);
    for (double b : {1e-300, 1e-8, 1.0, 1e8, 1e300}) EXPECT_GT(roundBoundUp(b), b);
}

TEST(Bounded, CertainSignsAtTheirBoundary) {
    EXPECT_TRUE((Bounded{1.0, 0.5}).certainlyPositive());
    EXPECT_FALSE((Bounded{1.0, 1.0}).certainlyPositive());  // could be exactly 0
    EXPECT_FALSE((Bounded{1.0, 1.0}).certainlyNegative());
    EXPECT_TRUE((Bounded{-1.0, 0.5}).certainlyNegative());
    EXPECT_FALSE((Bounded{-1.0, 1.0}).certainlyNegative());
    EXPECT_FALSE(exactly(0.0).certainlyPositive());
    EXPECT_FALSE(exactly(0.0).certainlyNegative());
    EXPECT_TRUE(exactly(0x1p-1074).certainlyPositive());
}

TEST(CertainSignOfDifference, DecidesOnlyWhenTheBoundsSeparate) {
    EXPECT_EQ(certainSignOfDifference(exactly(1.0), exactly(2.0)), -1);
    EXPECT_EQ(certainSignOfDifference(exactly(2.0), exactly(1.0)), 1);
    EXPECT_EQ(certainSignOfDifference(exactly(1.0), exactly(1.0)), 0);
    EXPECT_EQ(certainSignOfDifference({1.0, 0.4}, {2.0, 0.4}), -1);
    EXPECT_EQ(certainSignOfDifference({1.0, 0.5}, {2.0, 0.5}), 0);  // the intervals touch
    EXPECT_EQ(certainSignOfDifference({2.0, 0.5}, {1.0, 0.5}), 0);
    EXPECT_EQ(certainSignOfDifference({2.0, 0.4}, {1.0, 0.4}), 1);
    // 1 + 2^-52 and 1 differ by one ulp: exactly given, the sign is certain.
    EXPECT_EQ(certainSignOfDifference(exactly(1.0 + 0x1p-52), exactly(1.0)), 1);
}

TEST(CertainSignOfDifference, IsNeverWrong) {
    for (int i = 0; i < kIterations; ++i) {
        std::mt19937_64 rng(i);
        const Sample a = randomSample(rng);
        Sample b = randomSample(rng);
        if (i % 3 == 0) b = a;  // the same exact value: never a certain sign
        if (i % 3 == 1) {       // one ulp away, exactly known
            const double v = std::nextafter(a.b.value, 0.0);
            b = {exactly(v), exactOf(v)};
        }
        const int s = certainSignOfDifference(a.b, b.b);
        const int exact = sgn(Rational(a.exact - b.exact));
        if (s != 0) {
            ASSERT_EQ(s, exact) << "seed " << i;
        }
        if (i % 3 == 0) {
            ASSERT_EQ(s, 0) << "seed " << i;
        }
    }
}

}  // namespace
}  // namespace rt
