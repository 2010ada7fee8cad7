// parseSceneNumber: the syntax it accepts, what it refuses and why, and the exact value it
// keeps beside the nearest double.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <utility>
#include <vector>
#include <string>

#include "raytracer/exact.h"
#include "raytracer/scene_number.h"

namespace rt {
namespace {

using exact::Rational;

std::string nameOf(NumberStatus status) {
    switch (status) {
        case NumberStatus::Ok: return "Ok";
        case NumberStatus::NotANumber: return "NotANumber";
        case NumberStatus::OutOfRange: return "OutOfRange";
        case NumberStatus::TooManyDigits: return "TooManyDigits";
    }
    return "unknown";
}

SceneNumber parseOk(const std::string& text) {
    SceneNumber n;
    EXPECT_EQ(nameOf(parseSceneNumber(text, n)), "Ok") << "'" << text << "'";
    return n;
}

std::string statusOf(const std::string& text) {
    SceneNumber n;
    return nameOf(parseSceneNumber(text, n));
}

mpz_class pow10(unsigned long n) {
    mpz_class p;
    mpz_ui_pow_ui(p.get_mpz_t(), 10, n);
    return p;
}

Rational exactOf(double d) {
    Rational q;
    mpq_set_d(q.get_mpq_t(), d);
    return q;
}

TEST(SceneNumber, AcceptsEveryDecimalForm) {
    struct Case {
        const char* text;
        double value;
        Rational exact;
    };
    const Case cases[] = {
        {"1", 1.0, Rational(1)},
        {"-0.5", -0.5, Rational(-1, 2)},
        {"+2", 2.0, Rational(2)},
        {"1e3", 1000.0, Rational(1000)},
        {"1.5E-2", 0.015, Rational(3, 200)},
        {".5", 0.5, Rational(1, 2)},
        {"5.", 5.0, Rational(5)},
        {"-.25", -0.25, Rational(-1, 4)},
        {"1e+2", 100.0, Rational(100)},
        {"007.50", 7.5, Rational(15, 2)},
        {"12.5e-1", 1.25, Rational(5, 4)},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.text);
        const SceneNumber n = parseOk(c.text);
        EXPECT_EQ(n.value, c.value);
        EXPECT_EQ(exact::toRational(n), c.exact);
    }
}

// Beyond the fast path (significand < 2^53, |exponent| <= 22) the double comes from a full
// conversion; the same forms must work there.
TEST(SceneNumber, AcceptsEveryFormBeyondTheFastPath) {
    struct Case {
        const char* text;
        double value;
        Rational exact;
    };
    const Case cases[] = {
        {".5e-30", 5e-31, Rational(mpz_class(5), pow10(31))},
        {"-.5e-30", -5e-31, Rational(mpz_class(-5), pow10(31))},
        {"5.e30", 5e30, Rational(mpz_class(5) * pow10(30))},
        {"+5.E+30", 5e30, Rational(mpz_class(5) * pow10(30))},
        {"1.5e-300", 1.5e-300, Rational(mpz_class(15), pow10(301))},
        {"9007199254740993", 9007199254740992.0, Rational(mpz_class("9007199254740993"))},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.text);
        const SceneNumber n = parseOk(c.text);
        EXPECT_EQ(n.value, c.value);
        Rational expected = c.exact;
        expected.canonicalize();
        EXPECT_EQ(exact::toRational(n), expected);
    }
}

TEST(SceneNumber, RejectsWhatIsNotADecimalLiteral) {
    for (const char* text : {"inf", "nan", "-inf", "infinity", "NaN", "1e", "1e+", "1e-", "--1",
                             "+-1", "0x10", "1.2.3", "", "1,5", "+", "-", ".", "e5", "1 ", " 1",
                             "1f", "1e5.0", "1..2", "1ee5"}) {
        EXPECT_EQ(statusOf(text), "NotANumber") << "'" << text << "'";
    }
}

TEST(SceneNumber, RejectsAnEmbeddedNulByte) {
    EXPECT_EQ(statusOf(std::string("1\0" "2", 3)), "NotANumber");
}

TEST(SceneNumber, RefusesValuesBeyondADouble) {
    EXPECT_EQ(statusOf("1e400"), "OutOfRange");
    EXPECT_EQ(statusOf("-1e400"), "OutOfRange");
    EXPECT_EQ(statusOf("1e-400"), "OutOfRange");
    EXPECT_EQ(statusOf("1.8e308"), "OutOfRange");
    EXPECT_EQ(statusOf("1e99999999999999999999"), "OutOfRange");
    // Subnormal: below the smallest normal double.
    EXPECT_EQ(statusOf("1e-310"), "OutOfRange");
    EXPECT_EQ(statusOf("2.2e-308"), "OutOfRange");
}

TEST(SceneNumber, AcceptsTheLargestDouble) {
    const SceneNumber n = parseOk("1.7976931348623157e308");
    EXPECT_EQ(n.value, std::numeric_limits<double>::max());
}

TEST(SceneNumber, AcceptsSmallNormalDoubles) {
    EXPECT_EQ(parseOk("1e-307").value, 1e-307);
    EXPECT_EQ(parseOk("1e-300").value, 1e-300);
}

// scene_number.h: OutOfRange only for a value "non-zero but below the smallest normal
// double"; every normal double must parse, including those in [DBL_MIN, 1e-307).
TEST(SceneNumber, AcceptsEveryNormalDoubleBelow1eMinus307) {
    EXPECT_EQ(parseOk("2.2250738585072014e-308").value, std::numeric_limits<double>::min());
    EXPECT_EQ(parseOk("5e-308").value, 5e-308);
    EXPECT_EQ(parseOk("9.9e-308").value, 9.9e-308);
}

TEST(SceneNumber, ZeroIsNeverOutOfRange) {
    for (const char* text : {"0", "0.0", "-0", "+0", "0e400", "0e-400", ".0", "0."}) {
        SCOPED_TRACE(text);
        const SceneNumber n = parseOk(text);
        EXPECT_EQ(n.value, 0.0);
        EXPECT_EQ(exact::toRational(n), Rational(0));
    }
    EXPECT_TRUE(std::signbit(parseOk("-0").value));
    EXPECT_FALSE(std::signbit(parseOk("0").value));
}

TEST(SceneNumber, OneTenthIsExactlyOneTenth) {
    const SceneNumber n = parseOk("0.1");
    EXPECT_EQ(n.value, 0.1);
    EXPECT_EQ(n.exact.kind(), ExactValue::Kind::Decimal);
    EXPECT_EQ(exact::toRational(n), Rational(1, 10));
    EXPECT_NE(exact::toRational(n), exactOf(0.1));  // not the double nearest to it
}

TEST(SceneNumber, KeepsEveryDigitOfALongDecimal) {
    const SceneNumber n = parseOk("1234567890.123456789012345");  // 25 significant digits
    EXPECT_EQ(n.exact.kind(), ExactValue::Kind::LongDecimal);
    EXPECT_EQ(n.value, 1234567890.123456789012345);
    Rational expected25(mpz_class("1234567890123456789012345"), pow10(15));
    expected25.canonicalize();
    EXPECT_EQ(exact::toRational(n), expected25);

    const SceneNumber negative = parseOk("-0.0000000000000000000000001234567890123456789");
    EXPECT_EQ(negative.exact.kind(), ExactValue::Kind::LongDecimal);
    Rational expected(mpz_class("-1234567890123456789"), pow10(43));  // 43 decimals
    expected.canonicalize();
    EXPECT_EQ(exact::toRational(negative), expected);
}

TEST(SceneNumber, EighteenAndNineteenDigits) {
    const SceneNumber n = parseOk("123456789012345678");
    EXPECT_EQ(n.exact.kind(), ExactValue::Kind::Decimal);
    EXPECT_EQ(exact::toRational(n), Rational(mpz_class("123456789012345678")));
    const SceneNumber n19 = parseOk("1234567890123456789");
    EXPECT_EQ(n19.value, 1234567890123456789.0);
    EXPECT_EQ(exact::toRational(n19), Rational(mpz_class("1234567890123456789")));
}

TEST(SceneNumber, LeadingAndTrailingZerosKeepTheValue) {
    const SceneNumber n = parseOk("1.50000000000000000000000000000");
    EXPECT_EQ(n.value, 1.5);
    EXPECT_EQ(exact::toRational(n), Rational(3, 2));
    const SceneNumber m = parseOk("000000000000000000000000000002.5");
    EXPECT_EQ(m.exact.kind(), ExactValue::Kind::Decimal);  // two significant digits
    EXPECT_EQ(m.value, 2.5);
    EXPECT_EQ(exact::toRational(m), Rational(5, 2));
    const SceneNumber z = parseOk("-0.000000000000000000000000000000000000000000000000000000000000000000025");
    EXPECT_EQ(z.value, -2.5e-68);
    Rational expected(mpz_class(-25), pow10(69));
    expected.canonicalize();
    EXPECT_EQ(exact::toRational(z), expected);
}

// Past 18 digits the double is still the nearest one (from_chars rounds correctly), not the
// rounding of a truncated significand.
TEST(SceneNumber, LongDecimalsRoundToTheNearestDouble) {
    // 2^53 + 1 = 9007199254740993 lies halfway between two doubles; the digits after it decide.
    EXPECT_EQ(parseOk("9007199254740993.0000000000000000001").value, 9007199254740994.0);
    EXPECT_EQ(parseOk("9007199254740992.9999999999999999999").value, 9007199254740992.0);
    EXPECT_EQ(parseOk("0.1000000000000000055511151231257827").value, 0.1);
    EXPECT_EQ(parseOk("123456789012345678901234567890").value, 123456789012345678901234567890.0);
}

// At most kMaxSignificantDigits significant digits: leading zeros do not count, trailing ones do.
TEST(SceneNumber, RefusesMoreThanTheMaximumSignificantDigits) {
    const std::string thousand = "1." + std::string(kMaxSignificantDigits - 1, '3');
    const SceneNumber n = parseOk(thousand);
    EXPECT_NEAR(n.value, 4.0 / 3.0, 1e-15);
    EXPECT_EQ(statusOf(thousand + "3"), "TooManyDigits");
    EXPECT_EQ(statusOf("1." + std::string(kMaxSignificantDigits, '0')), "TooManyDigits");
    EXPECT_EQ(parseOk("0.000" + std::string(kMaxSignificantDigits, '0') + "5e1010").value, 5e6);
    EXPECT_EQ(statusOf(std::string(1 << 20, '1') + "e-1048570"), "TooManyDigits");
}

TEST(SceneNumber, ADoubleGivenThroughTheApiIsExactlyThatDouble) {
    const SceneNumber n(0.1);
    // Its exact value is a decimal of 55 digits, written out: the long form.
    EXPECT_EQ(n.exact.kind(), ExactValue::Kind::LongDecimal);
    EXPECT_EQ(n.exact, parseOk("0.1000000000000000055511151231257827021181583404541015625").exact);
    EXPECT_EQ(exact::toRational(n),
              Rational(mpz_class("3602879701896397"), mpz_class("36028797018963968")));
    EXPECT_EQ(exact::toRational(SceneNumber(-0x1p-1074)),
              Rational(mpz_class(-1), mpz_class(1) << 1074));
    EXPECT_EQ(exact::toRational(SceneNumber(0x1p100)), Rational(mpz_class(1) << 100));
}

TEST(SceneNumber, FromDecimalScalesByPowersOfTen) {
    EXPECT_EQ(exact::toRational(ExactValue::fromDecimal(-15, -1)), Rational(-3, 2));
    EXPECT_EQ(exact::toRational(ExactValue::fromDecimal(7, 3)), Rational(7000));
    EXPECT_EQ(exact::toRational(ExactValue::fromLongDecimal(true, "25", -2)), Rational(-1, 4));
}

// Canonical values: equal values share one representation, so a comparison of
// representations (what Sphere::hasSameExactGeometry does) is a comparison of values.
TEST(SceneNumber, EqualValuesWrittenDifferentlyAreOneValue) {
    const ExactValue two = parseOk("2").exact;
    for (const char* text : {"2.0", "+2.000", "20e-1", "0.2e1", "002", "2000000000000000000000e-21",
                             "2.0000000000000000000000000000"})
        EXPECT_EQ(parseOk(text).exact, two) << text;
    EXPECT_EQ(SceneNumber(2.0).exact, two);
    EXPECT_EQ(ExactValue::fromDecimal(200, -2), two);
    EXPECT_EQ(ExactValue::fromLongDecimal(false, "000200", -2), two);
    const ExactValue zero = parseOk("0").exact;
    for (const char* text : {"-0", "0.0", "0e5", "-0.000", "+0", ".0e-7"}) EXPECT_EQ(parseOk(text).exact, zero) << text;
    EXPECT_EQ(SceneNumber(-0.0).exact, zero);
    // Long decimals: the same digits however placed, and one entry in the store.
    const ExactValue longOne = parseOk("1.0000000000000000000001").exact;
    EXPECT_EQ(longOne.kind(), ExactValue::Kind::LongDecimal);
    EXPECT_EQ(parseOk("10000000000000000000001e-22").exact, longOne);
    EXPECT_EQ(parseOk("1.00000000000000000000010000").exact, longOne);
    EXPECT_EQ(&parseOk("0.10000000000000000000001e1").exact.longDigits(), &longOne.longDigits());
    // And values that differ stay apart, however close.
    EXPECT_FALSE(parseOk("2.0000000000000000000000000001").exact == two);
    EXPECT_FALSE(parseOk("-2").exact == two);
    EXPECT_FALSE(parseOk("1.0000000000000000000002").exact == longOne);
    EXPECT_FALSE(parseOk("-1.0000000000000000000001").exact == longOne);
    EXPECT_FALSE(SceneNumber(0.1).exact == parseOk("0.1").exact);
    EXPECT_FALSE(parseOk("0.2e2").exact == two);
}

// The canonical form's promise, tried on seeded random decimals written in random ways: two
// representations are equal exactly when their exact values are.
TEST(SceneNumber, RepresentationsAreEqualExactlyWhenValuesAre) {
    std::mt19937_64 rng(6837);
    auto spell = [&](const std::string& digits, int pointAt, int shift) {
        // digits with the point after pointAt digits, written as digits' * 10^shift with
        // zeros added on either side.
        std::string text = std::string(rng() % 3, '0') + digits.substr(0, static_cast<size_t>(pointAt)) + "." +
                           digits.substr(static_cast<size_t>(pointAt)) + std::string(rng() % 4, '0');
        return text + "e" + std::to_string(shift);
    };
    std::vector<std::pair<std::string, Rational>> numbers;
    for (int i = 0; i < 400; ++i) {
        // Few distinct values, so that many pairs are equal: 1 to 30 digits, some trailing zeros.
        const int length = 1 + static_cast<int>(rng() % 30);
        std::string digits(static_cast<size_t>(length), '0');
        for (auto& c : digits) c = static_cast<char>('0' + rng() % 3);
        const int pointAt = static_cast<int>(rng() % (digits.size() + 1));
        const int shift = static_cast<int>(rng() % 5) - 2;
        std::string text = spell(digits, pointAt, shift);
        if (rng() % 2) text.insert(text.begin(), '-');
        numbers.emplace_back(text, exact::toRational(parseOk(text)));
    }
    int equalPairs = 0;
    for (size_t a = 0; a < numbers.size(); ++a) {
        for (size_t b = a + 1; b < numbers.size(); ++b) {
            const bool sameValue = numbers[a].second == numbers[b].second;
            equalPairs += sameValue;
            EXPECT_EQ(parseOk(numbers[a].first).exact == parseOk(numbers[b].first).exact, sameValue)
                << numbers[a].first << " vs " << numbers[b].first;
        }
    }
    EXPECT_GT(equalPairs, 20);  // the test met equal values written differently
    // Doubles given through the API agree with the decimals of their exact values.
    for (int i = 0; i < 200; ++i) {
        const double x = std::ldexp(static_cast<double>(rng() % 100000) - 50000, static_cast<int>(rng() % 40) - 20);
        const SceneNumber n(x);
        const Rational q(x);
        char text[64];
        std::snprintf(text, sizeof text, "%.17g", x);
        EXPECT_EQ(exact::toRational(n), q);
        EXPECT_EQ(n.exact == parseOk(text).exact, exact::toRational(parseOk(text)) == q) << text;
    }
}

}  // namespace
}  // namespace rt
