#include "raytracer/decimal_normal.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include <gmpxx.h>

namespace rt {

namespace {

__extension__ typedef unsigned __int128 UInt128;

// Edges at most this large keep every product of two below 2^124, every difference of two
// products below 2^125: no component overflows.
constexpr Int128 kMaxEdge = Int128(1) << 62;
// Powers of ten exact in 80-bit long double (5^27 < 2^64), and in 128-bit integers.
constexpr int kMaxLongDoublePower = 27;
constexpr int kMaxShift = 19;

// 2^-64: the unit roundoff of the 64-bit significand of x87 long double.
constexpr long double kLongRoundoff = 0x1p-64L;

template <typename T, int N>
struct Powers {
    T value[N + 1];
    constexpr Powers(int base) : value{} {
        value[0] = 1;
        for (int i = 1; i <= N; ++i) value[i] = value[i - 1] * base;
    }
};
constexpr Powers<Int128, kMaxLongDoublePower> kPowersOfFive(5);
constexpr Powers<Int128, kMaxShift> kPowersOfTen(10);
constexpr Powers<long double, kMaxLongDoublePower> kLongPowersOfTen(10);

long double powerOfTen(int exponent) { return kLongPowersOfTen.value[exponent]; }

Int128 magnitude(Int128 x) { return x < 0 ? -x : x; }

// x * 10^e as a long double, within 2 roundings (the conversion, the scaling); nullopt if
// 10^|e| is not exact.
std::optional<long double> approximate(Int128 x, int e) {
    if (e > kMaxLongDoublePower || e < -kMaxLongDoublePower) return std::nullopt;
    const auto v = static_cast<long double>(x);
    return e >= 0 ? v * powerOfTen(e) : v / powerOfTen(-e);
}

// x * 10^e when that is a double exactly (the common case of integer or binary-fraction
// coordinates, where an approximation could never tell the truncation).
std::optional<double> exactDouble(Int128 x, int e) {
    if (e < -kMaxLongDoublePower || e > kMaxLongDoublePower) return std::nullopt;
    Int128 m = x;
    const int k = e < 0 ? -e : e;
    const Int128 five = kPowersOfFive.value[k];
    if (e < 0) {
        if (m % five != 0) return std::nullopt;
        m /= five;
    } else {
        if (magnitude(m) > (Int128(1) << 124) / five) return std::nullopt;
        m *= five;
    }
    const auto d = static_cast<double>(m);
    if (static_cast<Int128>(d) != m) return std::nullopt;
    return std::ldexp(d, e);
}

// A long double rounded toward zero to a double. Truncation is monotonic, so a value known
// to lie within an interval truncates as both its ends do, when they agree (truncation()).
double truncate(long double v) {
    double d = static_cast<double>(v);
    // One step toward zero if rounding went away from it (d is then finite and non-zero:
    // its magnitude's bit pattern less one is the next double down).
    if (std::fabs(static_cast<long double>(d)) > std::fabs(v)) d = std::bit_cast<double>(std::bit_cast<uint64_t>(d) - 1);
    return d;
}
// When the ends of the interval truncate to neighbouring doubles, the exact value truncates
// to the one farther from zero iff its magnitude is at least that double's: atLeast(c)
// answers that exactly.
template <typename AtLeast>
std::optional<double> truncation(long double approx, long double error, AtLeast atLeast) {
    const long double lo = approx - error;
    const long double hi = approx + error;
    if (lo <= 0 && hi >= 0) return std::nullopt;
    const double a = truncate(lo);
    const double b = truncate(hi);
    if (a == b) return a;
    const double inner = std::fabs(a) < std::fabs(b) ? a : b;
    const double outer = std::fabs(a) < std::fabs(b) ? b : a;
    if (std::nextafter(inner, outer) != outer) return std::nullopt;
    const std::optional<bool> reaches = atLeast(outer);
    if (!reaches) return std::nullopt;
    return *reaches ? outer : inner;
}

// |x| as an exact integer.
mpz_class toMpz(Int128 x) {
    const auto m = static_cast<UInt128>(x < 0 ? -x : x);
    const uint64_t words[2] = {static_cast<uint64_t>(m), static_cast<uint64_t>(m >> 64)};
    mpz_class z;
    mpz_import(z.get_mpz_t(), 2, -1, sizeof(uint64_t), 0, 0, words);
    return z;
}

// A non-zero finite double's magnitude as significand * 2^exponent, the significand an integer.
void split(double c, mpz_class& significand, int& exponent) {
    int e = 0;
    const double m = std::frexp(std::fabs(c), &e);
    significand = mpz_class(std::ldexp(m, 53));  // exact: 53 bits
    exponent = e - 53;
}

mpz_class powerOfTenMpz(int k) {
    mpz_class p;
    mpz_ui_pow_ui(p.get_mpz_t(), 10, static_cast<unsigned long>(k));
    return p;
}

// Whether |x| * 10^e >= |c|, exactly.
bool atLeast(Int128 x, int e, double c) {
    mpz_class m;
    int q = 0;
    split(c, m, q);
    mpz_class left = toMpz(x);
    if (e > 0) left *= powerOfTenMpz(e);
    if (e < 0) m *= powerOfTenMpz(-e);
    if (q < 0) left <<= static_cast<unsigned>(-q);
    if (q > 0) m <<= static_cast<unsigned>(q);
    return left >= m;
}

}  // namespace

std::optional<DecimalNormal> decimalNormal(const std::array<ExactValue, 3>* const v[3]) {
    Int128 e1[3], e2[3];
    int scale[3];
    for (int i = 0; i < 3; ++i) {
        int lowest = 0;
        for (int k = 0; k < 3; ++k) {
            const ExactValue& x = (*v[k])[static_cast<size_t>(i)];
            if (x.kind() != ExactValue::Kind::Decimal) return std::nullopt;
            if (k == 0 || x.exponent() < lowest) lowest = x.exponent();
        }
        Int128 at[3];
        for (int k = 0; k < 3; ++k) {
            const ExactValue& x = (*v[k])[static_cast<size_t>(i)];
            const int shift = x.exponent() - lowest;
            if (shift > kMaxShift) return std::nullopt;
            at[k] = Int128(x.significand()) * kPowersOfTen.value[shift];  // |significand| < 10^18
        }
        e1[i] = at[1] - at[0];
        e2[i] = at[2] - at[0];
        if (magnitude(e1[i]) >= kMaxEdge || magnitude(e2[i]) >= kMaxEdge) return std::nullopt;
        scale[i] = lowest;
    }
    DecimalNormal n;
    n.component[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n.component[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n.component[2] = e1[0] * e2[1] - e1[1] * e2[0];
    n.exponent[0] = scale[1] + scale[2];
    n.exponent[1] = scale[2] + scale[0];
    n.exponent[2] = scale[0] + scale[1];
    return n;
}

std::optional<std::array<double, 3>> truncatedNormal(const DecimalNormal& n) {
    std::array<double, 3> out{};
    for (int i = 0; i < 3; ++i) {
        const auto approx = approximate(n.component[i], n.exponent[i]);
        if (!approx) return std::nullopt;
        // Within 2 roundings; 8 leaves room for the roundings of the interval's ends. A value
        // that is a double itself is never told this way: it is recognised exactly.
        const Int128 x = n.component[i];
        const int e = n.exponent[i];
        auto d = truncation(*approx, 8 * kLongRoundoff * std::fabs(*approx),
                            [&](double c) -> std::optional<bool> { return atLeast(x, e, c); });
        if (!d) d = exactDouble(n.component[i], n.exponent[i]);
        if (!d) return std::nullopt;
        out[static_cast<size_t>(i)] = *d;
    }
    return out;
}

std::optional<std::array<double, 3>> truncatedUnitNormal(const DecimalNormal& n) {
    std::array<double, 3> out{};
    long double c[3];
    int nonZero = 0;
    for (int i = 0; i < 3; ++i) {
        const auto approx = approximate(n.component[i], n.exponent[i]);
        if (!approx) return std::nullopt;
        c[i] = *approx;
        if (n.component[i] != 0) ++nonZero;
    }
    // A rational unit-vector component is a double only when it is 0 or +-1 (p / 2^k with p
    // odd would need 4^k - p^2, which is 3 mod 4, to be a sum of two squares). +-1 is what
    // exact::unitVector's 512-bit arithmetic gives only if that is exact, for a component that
    // is itself a double; otherwise its rounded root may leave it a step below: let it say.
    if (nonZero == 1) {
        for (int i = 0; i < 3; ++i) {
            if (n.component[i] == 0) continue;
            if (!exactDouble(n.component[i], n.exponent[i])) return std::nullopt;
            out[static_cast<size_t>(i)] = n.component[i] > 0 ? 1.0 : -1.0;
        }
        return out;
    }
    const long double length = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    // For a component the approximation leaves between two doubles: u_i^2 = T_i / S with
    // T_j = I_j^2 10^(2 (e_j - lowest)), S = sum T_j, integers; |u_i| >= c iff T_i >= c^2 S.
    std::optional<std::array<mpz_class, 3>> squares;
    mpz_class sum;
    auto reaches = [&](int i, double c) -> std::optional<bool> {
        if (!squares) {
            squares.emplace();
            const int lowest = std::min({n.exponent[0], n.exponent[1], n.exponent[2]});
            for (size_t j = 0; j < 3; ++j) {
                mpz_class t = toMpz(n.component[j]);
                t *= t;
                t *= powerOfTenMpz(2 * (n.exponent[j] - lowest));
                (*squares)[j] = t;
            }
            sum = (*squares)[0] + (*squares)[1] + (*squares)[2];
        }
        mpz_class m;
        int q = 0;
        split(c, m, q);
        mpz_class left = (*squares)[static_cast<size_t>(i)];
        mpz_class right = m * m * sum;
        if (q < 0) left <<= static_cast<unsigned>(-2 * q);
        if (q > 0) right <<= static_cast<unsigned>(2 * q);
        return left >= right;
    };
    for (int i = 0; i < 3; ++i) {
        if (n.component[i] == 0) {
            out[static_cast<size_t>(i)] = 0.0;
            continue;
        }
        const long double u = c[i] / length;
        // Components within 2 roundings, squares and sum 7, the root 4.5, the quotient 7.5
        // (first order); 12 covers those, the higher orders and the interval's ends.
        const auto d = truncation(u, 12 * kLongRoundoff * std::fabs(u), [&](double c) { return reaches(i, c); });
        if (!d) return std::nullopt;
        out[static_cast<size_t>(i)] = *d;
    }
    return out;
}

}  // namespace rt
