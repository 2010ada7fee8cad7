#pragma once
// A number as the scene file wrote it: the nearest double, which the fast paths compute
// with, and its exact value, which the exact fallback (exact.h) decides with. "0.1" in a scene
// means one tenth, not the double nearest to it, and the rendered image must say so.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace rt {

// A number's exact value, in one canonical representation: equal values are represented
// alike, so "2", "2.0", "20e-1" and the double 2.0 compare equal as cheaply as identical text.
//  - Decimal: significand * 10^exponent with at most 18 significant digits and no trailing
//    zero in the significand (zero is 0 * 10^0);
//  - LongDecimal: more significant digits than that, also without trailing zeros, their text
//    kept once in a process-wide store (equal digit strings share one entry);
//  - Binary: only an infinite or NaN double (it has no exact value; nothing accepts it).
// A finite double is converted to the decimal that is its exact value.
class ExactValue {
public:
    // The exact value of a double (the value of numbers given through the C++ API).
    static ExactValue fromDouble(double value);
    // significand * 10^exponent.
    static ExactValue fromDecimal(int64_t significand, int32_t exponent);
    // -+digits * 10^exponent, digits a decimal digit string of any length.
    static ExactValue fromLongDecimal(bool negative, std::string digits, int32_t exponent);
    // The shortest decimal that rounds to value (finite): std::to_chars's, read back.
    static ExactValue shortestDecimalOf(double value);

    enum class Kind : int32_t { Decimal, Binary, LongDecimal };
    Kind kind() const { return m_kind; }
    int64_t significand() const { return m_significand; }
    int32_t exponent() const { return m_exponent; }
    double binaryValue() const;
    // For Kind::LongDecimal: the signed digit string ("-123...") to scale by 10^exponent().
    const std::string& longDigits() const;

    // Equal values, decided on the canonical representation alone (no arithmetic). NaN
    // compares equal to itself here: what matters is that the same input ties.
    bool operator==(const ExactValue& o) const {
        return m_kind == o.m_kind && m_significand == o.m_significand && m_exponent == o.m_exponent;
    }

private:
    int64_t m_significand = 0;  // Binary: the double's bits; LongDecimal: index in the store
    int32_t m_exponent = 0;
    Kind m_kind = Kind::Decimal;
};

struct SceneNumber {
    double value = 0.0;
    ExactValue exact;

    SceneNumber() = default;
    SceneNumber(double v) : value(v), exact(ExactValue::fromDouble(v)) {}  // NOLINT: implicit
    SceneNumber(double v, ExactValue e) : value(v), exact(e) {}
};

struct SceneVec3 {
    SceneNumber x, y, z;
    SceneVec3() = default;
    SceneVec3(double a, double b, double c) : x(a), y(b), z(c) {}
    SceneVec3(SceneNumber a, SceneNumber b, SceneNumber c) : x(a), y(b), z(c) {}
    const SceneNumber& operator[](int i) const { return i == 0 ? x : i == 1 ? y : z; }
};

// Whether number.exact is the shortest decimal that rounds to number.value, so that it need
// not be kept: ExactValue::shortestDecimalOf(number.value) gives it back. True for every decimal
// of at most 15 significant digits (no two such decimals round to the same double: DBL_DIG),
// which is what scene files write; checked cheaply, so a few others answer false.
bool isShortestDecimal(const SceneNumber& number);

// The powers of ten that are exact doubles: a significand below 2^53 times or divided by one of
// them rounds correctly in one operation (Clinger's fast path).
inline constexpr double kExactPowersOfTen[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                               1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                               1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// The plain decimal at p, [+-]digits[.digits] with at least one and at most 15 digits in all
// (leading zeros too), none of it past stop: its number exactly as parseSceneNumber reads it
// (the significand and exponent of the digits as written, zero as 0 * 10^0, the nearest double
// by Clinger's fast path), and the end of its characters; null for any other spelling. What
// may follow it (a space, a brace, a line's end) is each reader's to check. The one reader of
// plain decimals that the fast paths of scenes (plain_block_cursor.h) and meshes
// (obj_reader.cpp) share: each is checked against parseSceneNumber.
inline const char* scanPlainDecimal(const char* p, const char* stop, SceneNumber& out) {
    bool negative = false;
    if (p < stop && (*p == '-' || *p == '+')) negative = *p++ == '-';
    int64_t significand = 0;
    long digits = 0;
    // Digits past the fifteenth are scanned but not accumulated (the number is refused then),
    // so the significand cannot overflow.
    auto scanDigits = [&] {
        for (; p < stop && *p >= '0' && *p <= '9'; ++p)
            if (++digits <= 15) significand = significand * 10 + (*p - '0');
    };
    scanDigits();
    int afterPoint = 0;
    if (p < stop && *p == '.') {
        ++p;
        const long before = digits;
        scanDigits();
        afterPoint = static_cast<int>(digits - before);
    }
    if (digits == 0 || digits > 15) return nullptr;
    const double value = static_cast<double>(significand) / kExactPowersOfTen[afterPoint];
    out = SceneNumber(negative ? -value : value,
                      ExactValue::fromDecimal(negative ? -significand : significand, -afterPoint));
    return p;
}

enum class NumberStatus { Ok, NotANumber, OutOfRange, TooManyDigits };

// Exact arithmetic on a number costs in proportion to its digits; more than this many
// significant digits is refused (no scene needs them).
inline constexpr int kMaxSignificantDigits = 1000;

// Geometry (coordinates, radii, sizes, depth ranges) is limited to magnitudes in
// [1e-100, 1e100] or zero: then products of a few such numbers, as every intersection
// computes, stay finite and normal in double precision, and the error bounds hold.
inline constexpr double kMaxGeometryMagnitude = 1e100;
inline constexpr double kMinGeometryMagnitude = 1e-100;
inline bool isGeometryMagnitude(double v) {
    const double a = v < 0 ? -v : v;
    return a == 0 || (a >= kMinGeometryMagnitude && a <= kMaxGeometryMagnitude);
}

// Parses a whole token as a decimal literal: [+-] digits [. digits] [(e|E) [+-] digits], at
// least one digit before the exponent. Rejects "inf", "nan", hex and trailing characters.
// OutOfRange: the value overflows a double, or is non-zero but below the smallest normal
// double (such a number cannot be computed with faithfully, so it is refused, not rounded).
// TooManyDigits: more than kMaxSignificantDigits significant digits.
NumberStatus parseSceneNumber(std::string_view text, SceneNumber& out);

}  // namespace rt
