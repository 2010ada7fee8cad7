// The tower of quadratic extensions (exact.h): arithmetic, signs decided exactly however
// close to zero, nested radicals, and exact::compare on ray depths.
#include <gtest/gtest.h>

#include "raytracer/exact.h"

namespace rt::exact {
namespace {

Rational dec(const char* text) {
    Rational q(text);  // "p/q" or an integer
    q.canonicalize();
    return q;
}

// 1.41421356 as the fraction 141421356/10^8.
Rational decimal(const char* digits, int decimals) {
    mpz_class p;
    mpz_ui_pow_ui(p.get_mpz_t(), 10, static_cast<unsigned long>(decimals));
    Rational q(mpz_class(digits), p);
    q.canonicalize();
    return q;
}

// Q(sqrt2): elements a + b sqrt2 are Number{a, b}.
Tower sqrt2Field() {
    Tower t;
    t.extend(Number{Rational(2)});
    return t;
}

// Q(sqrt2, sqrt3): Number{c0, c1, c2, c3} = (c0 + c1 sqrt2) + (c2 + c3 sqrt2) sqrt3.
Tower sqrt2sqrt3Field() {
    Tower t;
    t.extend(Number{Rational(2)});
    t.extend(Number{Rational(3)});
    return t;
}

TEST(Tower, LevelsAndLift) {
    Tower t;
    EXPECT_EQ(t.levels(), 0);
    EXPECT_EQ(t.constant(Rational(3)), (Number{Rational(3)}));
    t.extend(Number{Rational(2)});
    EXPECT_EQ(t.levels(), 1);
    EXPECT_EQ(t.constant(Rational(3)), (Number{Rational(3), Rational(0)}));
    t.extend(Number{Rational(3)});
    EXPECT_EQ(t.levels(), 2);
    EXPECT_EQ(t.lift(Number{Rational(1), Rational(5)}),
              (Number{Rational(1), Rational(5), Rational(0), Rational(0)}));
}

TEST(Tower, RationalSignAtLevelZero) {
    const Tower t;
    EXPECT_EQ(t.sign(Number{Rational(-1, 1000000)}), -1);
    EXPECT_EQ(t.sign(Number{Rational(0)}), 0);
    EXPECT_EQ(t.sign(Number{Rational(1, 1000000)}), 1);
}

TEST(Tower, AddSubScaleAreComponentwise) {
    const Tower t = sqrt2Field();
    const Number a{Rational(1), Rational(2)};
    const Number b{Rational(-3), Rational(1, 2)};
    EXPECT_EQ(t.add(a, b), (Number{Rational(-2), Rational(5, 2)}));
    EXPECT_EQ(t.sub(a, b), (Number{Rational(4), Rational(3, 2)}));
    EXPECT_EQ(t.scale(a, Rational(-1, 3)), (Number{Rational(-1, 3), Rational(-2, 3)}));
}

TEST(Tower, MultipliesInQSqrt2) {
    const Tower t = sqrt2Field();
    // (1 + 2 sqrt2)(3 - sqrt2) = 3 - sqrt2 + 6 sqrt2 - 4 = -1 + 5 sqrt2
    EXPECT_EQ(t.mul(Number{Rational(1), Rational(2)}, Number{Rational(3), Rational(-1)}),
              (Number{Rational(-1), Rational(5)}));
}

TEST(Tower, SqrtTwoSquaredIsExactlyTwo) {
    const Tower t = sqrt2Field();
    const Number sqrt2{Rational(0), Rational(1)};
    const Number square = t.mul(sqrt2, sqrt2);
    EXPECT_EQ(square, (Number{Rational(2), Rational(0)}));
    EXPECT_EQ(t.sign(t.sub(square, t.constant(Rational(2)))), 0);
}

TEST(Tower, SignOfSqrtTwoAgainstItsDecimals) {
    const Tower t = sqrt2Field();
    const Number sqrt2{Rational(0), Rational(1)};
    EXPECT_EQ(t.sign(t.sub(sqrt2, t.constant(decimal("141421356", 8)))), 1);
    EXPECT_EQ(t.sign(t.sub(sqrt2, t.constant(decimal("141421357", 8)))), -1);
    // sqrt2 = 1.41421356237309504880168872420969807856967187537694...
    EXPECT_EQ(t.sign(t.sub(sqrt2, t.constant(decimal("141421356237309504880168872420969807", 35)))), 1);
    EXPECT_EQ(t.sign(t.sub(sqrt2, t.constant(decimal("141421356237309504880168872420969808", 35)))), -1);
    EXPECT_EQ(t.sign(t.scale(sqrt2, Rational(-1))), -1);
}

TEST(Tower, SignFollowsTheRuleForEachCaseOfCoefficients) {
    const Tower t = sqrt2Field();
    EXPECT_EQ(t.sign(Number{Rational(0), Rational(-3)}), -1);  // a = 0: sign(b)
    EXPECT_EQ(t.sign(Number{Rational(0), Rational(3)}), 1);
    EXPECT_EQ(t.sign(Number{Rational(-3), Rational(0)}), -1);  // b = 0: sign(a)
    EXPECT_EQ(t.sign(Number{Rational(2), Rational(5)}), 1);    // same signs
    EXPECT_EQ(t.sign(Number{Rational(-2), Rational(-5)}), -1);
    EXPECT_EQ(t.sign(Number{Rational(2), Rational(-1)}), 1);   // 2 - sqrt2 > 0
    EXPECT_EQ(t.sign(Number{Rational(1), Rational(-1)}), -1);  // 1 - sqrt2 < 0
    EXPECT_EQ(t.sign(Number{Rational(-2), Rational(1)}), -1);  // sqrt2 - 2 < 0
    EXPECT_EQ(t.sign(Number{Rational(-1), Rational(1)}), 1);   // sqrt2 - 1 > 0
    EXPECT_EQ(t.sign(Number{Rational(0), Rational(0)}), 0);
}

TEST(Tower, SqrtOfZeroContributesNothing) {
    Tower t;
    t.extend(Number{Rational(0)});
    EXPECT_EQ(t.sign(Number{Rational(-1), Rational(7)}), -1);
    EXPECT_EQ(t.sign(Number{Rational(0), Rational(7)}), 0);
    EXPECT_EQ(t.mul(Number{Rational(0), Rational(1)}, Number{Rational(0), Rational(1)}),
              (Number{Rational(0), Rational(0)}));
}

// A rational square root (sqrt(9/4) = 3/2) is folded into the level below, and a level of
// radicand 9/4 over one of radicand 2 still multiplies and decides signs correctly.
TEST(Tower, RationalRootsAreFolded) {
    Tower t;
    t.extend(Number{Rational(2)});
    t.extend(Number{dec("9/4")});
    const Number rootOfNineQuarters = t.lift(Number{Rational(0), Rational(0), Rational(1)});
    EXPECT_EQ(t.sign(t.sub(rootOfNineQuarters, t.constant(dec("3/2")))), 0);
    EXPECT_EQ(t.sign(t.sub(rootOfNineQuarters, t.constant(dec("149/100")))), 1);
    EXPECT_EQ(t.sign(t.sub(rootOfNineQuarters, t.constant(dec("151/100")))), -1);
    // (3/2) sqrt2 vs sqrt(9/4) sqrt2: equal, though written in different coefficients.
    const Number a{Rational(0), dec("3/2"), Rational(0), Rational(0)};
    const Number b{Rational(0), Rational(0), Rational(0), Rational(1)};
    EXPECT_EQ(t.sign(t.sub(a, b)), 0);
    EXPECT_EQ(t.mul(b, b), (Number{dec("9/2"), Rational(0), Rational(0), Rational(0)}));
    // sqrt(9/4) - sqrt2 = 1.5 - 1.414... > 0: opposite signs at a folded level.
    EXPECT_EQ(t.sign(Number{Rational(0), Rational(-1), Rational(1), Rational(0)}), 1);
}

// Products skip zero halves; the result is the same as the full product.
TEST(Tower, SparseProductsEqualFullOnes) {
    const Tower t = sqrt2sqrt3Field();
    const Number a{Rational(1), Rational(0), Rational(0), Rational(2)};  // 1 + 2 sqrt6
    const Number b{Rational(0), Rational(3), Rational(0), Rational(0)};  // 3 sqrt2
    // (1 + 2 sqrt2 sqrt3)(3 sqrt2) = 3 sqrt2 + 12 sqrt3
    EXPECT_EQ(t.mul(a, b), (Number{Rational(0), Rational(3), Rational(12), Rational(0)}));
    EXPECT_EQ(t.mul(a, t.constant(Rational(0))), t.constant(Rational(0)));
    // (1 + 2 sqrt6)^2 = 25 + 4 sqrt6
    EXPECT_EQ(t.mul(a, a), (Number{Rational(25), Rational(0), Rational(0), Rational(4)}));
}

TEST(Tower, SqrtThreeMinusSqrtTwo) {
    const Tower t = sqrt2sqrt3Field();
    const Number sqrt2 = t.lift(Number{Rational(0), Rational(1)});
    const Number sqrt3{Rational(0), Rational(0), Rational(1), Rational(0)};
    const Number diff = t.sub(sqrt3, sqrt2);  // 0.31783724519578224472...
    EXPECT_EQ(t.sign(t.sub(diff, t.constant(decimal("3178", 4)))), 1);
    EXPECT_EQ(t.sign(t.sub(diff, t.constant(decimal("3179", 4)))), -1);
    EXPECT_EQ(t.sign(t.sub(diff, t.constant(decimal("3178372451957822447", 19)))), 1);
    EXPECT_EQ(t.sign(t.sub(diff, t.constant(decimal("3178372451957822448", 19)))), -1);
    // (sqrt3 - sqrt2)(sqrt3 + sqrt2) = 1 exactly.
    const Number product = t.mul(diff, t.add(sqrt3, sqrt2));
    EXPECT_EQ(product, t.constant(Rational(1)));
    EXPECT_EQ(t.sign(t.sub(product, t.constant(Rational(1)))), 0);
    // sqrt2 sqrt3 = sqrt6: (sqrt2 sqrt3)^2 = 6.
    const Number sqrt6 = t.mul(sqrt2, sqrt3);
    EXPECT_EQ(sqrt6, (Number{Rational(0), Rational(0), Rational(0), Rational(1)}));
    EXPECT_EQ(t.sign(t.sub(t.mul(sqrt6, sqrt6), t.constant(Rational(6)))), 0);
    // sqrt6 - 2.449489742783178 > 0 (sqrt6 = 2.44948974278317809819...)
    EXPECT_EQ(t.sign(t.sub(sqrt6, t.constant(decimal("2449489742783178", 15)))), 1);
    EXPECT_EQ(t.sign(t.sub(sqrt6, t.constant(decimal("2449489742783179", 15)))), -1);
}

TEST(Tower, NestedRadicalSqrtOfTwoPlusSqrtTwo) {
    Tower t = sqrt2Field();
    t.extend(Number{Rational(2), Rational(1)});  // sqrt(2 + sqrt2) = 2 cos(pi/8)
    const Number x{Rational(0), Rational(0), Rational(1), Rational(0)};
    EXPECT_EQ(t.mul(x, x), (Number{Rational(2), Rational(1), Rational(0), Rational(0)}));
    // 2 cos(pi/8) = 1.84775906502257351225...
    EXPECT_EQ(t.sign(t.sub(x, t.constant(decimal("184775906502257351", 17)))), 1);
    EXPECT_EQ(t.sign(t.sub(x, t.constant(decimal("184775906502257352", 17)))), -1);
    // x^2 - 2 - sqrt2 = 0
    EXPECT_EQ(t.sign(t.sub(t.mul(x, x), t.lift(Number{Rational(2), Rational(1)}))), 0);
}

// sqrt(2 + sqrt3) = (sqrt6 + sqrt2) / 2: a zero that needs every level to see.
TEST(Tower, NestedRadicalDenestsExactly) {
    Tower t = sqrt2sqrt3Field();
    t.extend(Number{Rational(2), Rational(0), Rational(1), Rational(0)});  // 2 + sqrt3
    Number y(8);
    y[4] = Rational(1);  // sqrt(2 + sqrt3)
    Number denested(8);
    denested[1] = Rational(1, 2);  // sqrt2 / 2
    denested[3] = Rational(1, 2);  // sqrt2 sqrt3 / 2
    EXPECT_EQ(t.sign(t.sub(y, denested)), 0);
    EXPECT_EQ(t.sign(t.sub(t.add(y, t.constant(Rational(1, 1000000000))), denested)), 1);
    EXPECT_EQ(t.sign(t.sub(y, t.add(denested, t.constant(Rational(1, 1000000000))))), -1);
    // The other root: -sqrt(2 + sqrt3) is not (sqrt6 + sqrt2) / 2.
    EXPECT_EQ(t.sign(t.sub(t.scale(y, Rational(-1)), denested)), -1);
}

TEST(Tower, DistinguishesNumbersEqualToDoublePrecision) {
    // sqrt(10^30 + 1) - 10^15 = 5 * 10^-16 (1 - ...) > 0, though in double it is 0.
    Tower t;
    mpz_class big;
    mpz_ui_pow_ui(big.get_mpz_t(), 10, 30);
    t.extend(Number{Rational(big + 1)});
    mpz_class root;
    mpz_ui_pow_ui(root.get_mpz_t(), 10, 15);
    const Number diff{Rational(-root), Rational(1)};
    EXPECT_EQ(t.sign(diff), 1);
    EXPECT_EQ(t.sign(t.sub(diff, t.constant(Rational(mpz_class(1), 2 * root)))), -1);
    EXPECT_EQ(t.sign(t.sub(diff, t.constant(Rational(mpz_class(1), 2 * root + 1)))), 1);
}

// Depths t = base + rootSign sqrt(radicand) in a ray's field.
TEST(ExactCompare, DepthsAgainstDepths) {
    const ExactRay ray;  // the rationals
    const Depth onePlusSqrt2{Number{Rational(1)}, Number{Rational(2)}, +1};   // 2.414...
    const Depth oneMinusSqrt2{Number{Rational(1)}, Number{Rational(2)}, -1};  // -0.414...
    const Depth three{Number{Rational(3)}, Number{Rational(0)}, -1};
    const Depth threeMinusSqrt4{Number{Rational(3)}, Number{Rational(4)}, -1};  // 1
    const Depth sqrt1{Number{Rational(0)}, Number{Rational(1)}, +1};            // 1
    EXPECT_EQ(compare(ray, onePlusSqrt2, three), -1);
    EXPECT_EQ(compare(ray, three, onePlusSqrt2), 1);
    EXPECT_EQ(compare(ray, onePlusSqrt2, onePlusSqrt2), 0);
    EXPECT_EQ(compare(ray, oneMinusSqrt2, onePlusSqrt2), -1);
    EXPECT_EQ(compare(ray, threeMinusSqrt4, sqrt1), 0);
    // sqrt(8) = 2 sqrt2 > sqrt2
    const Depth sqrt8{Number{Rational(0)}, Number{Rational(8)}, +1};
    const Depth sqrt2{Number{Rational(0)}, Number{Rational(2)}, +1};
    EXPECT_EQ(compare(ray, sqrt8, sqrt2), 1);
    EXPECT_EQ(compare(ray, sqrt2, sqrt8), -1);
}

TEST(ExactCompare, DepthsAgainstRationals) {
    const ExactRay ray;
    const Depth onePlusSqrt2{Number{Rational(1)}, Number{Rational(2)}, +1};
    EXPECT_EQ(compare(ray, onePlusSqrt2, Rational(12, 5)), 1);   // 2.414 > 2.4
    EXPECT_EQ(compare(ray, onePlusSqrt2, Rational(5, 2)), -1);   // 2.414 < 2.5
    const Depth fiveMinusSqrt9{Number{Rational(5)}, Number{Rational(9)}, -1};  // 2
    EXPECT_EQ(compare(ray, fiveMinusSqrt9, Rational(2)), 0);
    EXPECT_EQ(compare(ray, fiveMinusSqrt9, Rational(-2)), 1);
}

// The same value written at different levels of the ray's field compares equal: 2 sqrt2 as
// an element of Q(sqrt2) and sqrt(8) as a radicand.
TEST(ExactCompare, DepthsInAnExtendedField) {
    ExactRay ray;
    ray.field = sqrt2Field();
    const Depth twoSqrt2{Number{Rational(0), Rational(2)}, Number{Rational(0), Rational(0)}, +1};
    const Depth sqrt8{Number{Rational(0), Rational(0)}, Number{Rational(8), Rational(0)}, +1};
    EXPECT_EQ(compare(ray, twoSqrt2, sqrt8), 0);
    // sqrt(3 + 2 sqrt2) = 1 + sqrt2
    const Depth nested{Number{Rational(0), Rational(0)}, Number{Rational(3), Rational(2)}, +1};
    const Depth onePlusSqrt2{Number{Rational(1), Rational(1)}, Number{Rational(0), Rational(0)}, +1};
    EXPECT_EQ(compare(ray, nested, onePlusSqrt2), 0);
    const Depth nestedNegative{Number{Rational(0), Rational(0)}, Number{Rational(3), Rational(2)}, -1};
    EXPECT_EQ(compare(ray, nestedNegative, onePlusSqrt2), -1);
    EXPECT_EQ(compare(ray, nested, Rational(2414213562, 1000000000)), 1);
    EXPECT_EQ(compare(ray, nested, Rational(2414213563, 1000000000)), -1);
}

TEST(ExactToRational, DecimalAndBinary) {
    EXPECT_EQ(toRational(ExactValue::fromDecimal(1, -1)), dec("1/10"));
    EXPECT_EQ(toRational(ExactValue::fromDouble(0.5)), dec("1/2"));
    EXPECT_EQ(toRational(ExactValue::fromDouble(-3.0)), dec("-3"));
}

}  // namespace
}  // namespace rt::exact
