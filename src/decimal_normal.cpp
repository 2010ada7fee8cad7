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

// The unit normal from integers alone, for the common case of small components: with lowest
// the least of the exponents and m_i = I_i 10^(e_i - lowest), u_i = m_i / sqrt(M), M the sum of
// the m_j^2 (the power of ten cancels, and with it the scaling the 80-bit path does). The m_i
// are exact in 80-bit long doubles, so that approximation settles nearly every component;
// the rest are settled exactly, with no GMP: c <= |u_i| iff c^2 M <= m_i^2, that is, with c =
// C 2^k and C an integer of 53 bits, C^2 M <= m_i^2 2^-2k, integers of at most 256 bits, and
// the truncation is the double c with c <= |u_i| < next(c). No component can equal a double
// when two or more are non-zero (truncatedUnitNormal), so the test never meets a tie. Each
// |m_i| < 2^63 keeps M below 2^128; larger ones (or powers of ten too far apart) decline.
struct UInt256 {
    uint64_t word[4] = {0, 0, 0, 0};  // least significant first
};

UInt256 product(UInt128 a, UInt128 b) {
    const uint64_t a0 = static_cast<uint64_t>(a), a1 = static_cast<uint64_t>(a >> 64);
    const uint64_t b0 = static_cast<uint64_t>(b), b1 = static_cast<uint64_t>(b >> 64);
    const UInt128 p00 = UInt128(a0) * b0, p01 = UInt128(a0) * b1, p10 = UInt128(a1) * b0, p11 = UInt128(a1) * b1;
    UInt256 r;
    r.word[0] = static_cast<uint64_t>(p00);
    // The middle column: at most three 64-bit halves and a carry, below 2^66.
    const UInt128 middle = (p00 >> 64) + static_cast<uint64_t>(p01) + static_cast<uint64_t>(p10);
    r.word[1] = static_cast<uint64_t>(middle);
    const UInt128 high = (middle >> 64) + (p01 >> 64) + (p10 >> 64) + static_cast<uint64_t>(p11);
    r.word[2] = static_cast<uint64_t>(high);
    r.word[3] = static_cast<uint64_t>((high >> 64) + (p11 >> 64));
    return r;
}

// x 2^shift, for x 2^shift < 2^256.
UInt256 shifted(UInt128 x, int shift) {
    const uint64_t in[2] = {static_cast<uint64_t>(x), static_cast<uint64_t>(x >> 64)};
    UInt256 r;
    const int whole = shift / 64, bits = shift % 64;
    for (int i = 0; i < 2; ++i) {
        if (i + whole < 4) r.word[i + whole] |= bits == 0 ? in[i] : in[i] << bits;
        if (bits != 0 && i + whole + 1 < 4) r.word[i + whole + 1] |= in[i] >> (64 - bits);
    }
    return r;
}

bool lessOrEqual(const UInt256& a, const UInt256& b) {
    for (int i = 3; i >= 0; --i)
        if (a.word[i] != b.word[i]) return a.word[i] < b.word[i];
    return true;
}

int bitLength(UInt128 x) {
    const auto high = static_cast<uint64_t>(x >> 64);
    return high != 0 ? 128 - std::countl_zero(high) : 64 - std::countl_zero(static_cast<uint64_t>(x));
}

// Whether c <= m / sqrt(M), exactly, for the positive double c < 2 of the given bits (normal:
// c > 2^-1022), m > 0 and M > 0 below 2^128, m^2 of mSquaredBits bits.
bool belowOrAt(uint64_t bits, UInt128 mSquared, int mSquaredBits, UInt128 M) {
    // c = C 2^k, C the 53-bit significand, k = E - 1075 < -51: compare C^2 M with m^2 2^-2k.
    const uint64_t C = (bits & ((uint64_t(1) << 52) - 1)) | (uint64_t(1) << 52);
    const int twice = 2 * (1075 - static_cast<int>(bits >> 52));
    // C^2 M < 2^234: m^2 2^twice at least 2^234 is certainly larger.
    if (mSquaredBits - 1 + twice >= 234) return true;
    return lessOrEqual(product(UInt128(C) * C, M), shifted(mSquared, twice));
}

std::optional<std::array<double, 3>> integerUnitNormal(const DecimalNormal& n) {
    const int lowest = std::min({n.exponent[0], n.exponent[1], n.exponent[2]});
    UInt128 m[3];
    UInt128 M = 0;
    for (int i = 0; i < 3; ++i) {
        const int shift = n.exponent[i] - lowest;
        if (shift > kMaxShift) return std::nullopt;
        const auto power = static_cast<UInt128>(kPowersOfTen.value[shift]);
        const auto magnitudeI = static_cast<UInt128>(magnitude(n.component[i]));
        if (magnitudeI >= (UInt128(1) << 63) || magnitudeI * power >= (UInt128(1) << 63)) return std::nullopt;
        m[i] = magnitudeI * power;
        M += m[i] * m[i];
    }
    // m_i exact; the squares and their sum within 3 roundings, the root 2.5, the reciprocal
    // 3.5 and u_i 4.5 (first order): truncation's 12 covers them, the higher orders and the
    // interval's ends, as in truncatedUnitNormal.
    const long double c[3] = {static_cast<long double>(static_cast<uint64_t>(m[0])),
                              static_cast<long double>(static_cast<uint64_t>(m[1])),
                              static_cast<long double>(static_cast<uint64_t>(m[2]))};
    const long double inverseLength = 1.0L / std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    constexpr uint64_t kBelowOne = 0x3FEFFFFFFFFFFFFF;  // the largest double below 1
    std::array<double, 3> out{};
    for (int i = 0; i < 3; ++i) {
        if (m[i] == 0) continue;
        const UInt128 mSquared = m[i] * m[i];
        const int mSquaredBits = bitLength(mSquared);
        const long double u = c[i] * inverseLength;
        const std::optional<double> quick = truncation(u, 12 * kLongRoundoff * u, [&](double x) -> std::optional<bool> {
            return belowOrAt(std::bit_cast<uint64_t>(x), mSquared, mSquaredBits, M);
        });
        // Else from the nearest double, within a few units of the last place (and at least
        // 2^-64), below 1 as |u_i| is: consecutive positive doubles have consecutive bits.
        uint64_t bits = std::min(std::bit_cast<uint64_t>(quick ? *quick : static_cast<double>(u)), kBelowOne);
        bool settled = quick.has_value() && *quick < 1.0;
        for (int step = 0; step < 16 && !settled; ++step) {
            if (!belowOrAt(bits, mSquared, mSquaredBits, M))
                --bits;
            else if (bits < kBelowOne && belowOrAt(bits + 1, mSquared, mSquaredBits, M))
                ++bits;
            else
                settled = true;
        }
        if (!settled) return std::nullopt;
        const double magnitudeU = std::bit_cast<double>(bits);
        out[static_cast<size_t>(i)] = n.component[i] < 0 ? -magnitudeU : magnitudeU;
    }
    return out;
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
            // |significand| < 10^18; most corners of a mesh share the power of ten.
            at[k] = shift == 0 ? Int128(x.significand()) : Int128(x.significand()) * kPowersOfTen.value[shift];
        }
        e1[i] = at[1] - at[0];
        e2[i] = at[2] - at[0];
        if (magnitude(e1[i]) >= kMaxEdge || magnitude(e2[i]) >= kMaxEdge) return std::nullopt;
        scale[i] = lowest;
    }
    DecimalNormal n;
    // A small triangle's edges (below 2^31, as a mesh's nearly always are) in 64-bit products.
    constexpr Int128 kSmallEdge = Int128(1) << 31;
    bool small = true;
    for (int i = 0; i < 3; ++i) small = small && magnitude(e1[i]) < kSmallEdge && magnitude(e2[i]) < kSmallEdge;
    if (small) {
        int64_t a[3], b[3];
        for (int i = 0; i < 3; ++i) {
            a[i] = static_cast<int64_t>(e1[i]);
            b[i] = static_cast<int64_t>(e2[i]);
        }
        n.component[0] = a[1] * b[2] - a[2] * b[1];
        n.component[1] = a[2] * b[0] - a[0] * b[2];
        n.component[2] = a[0] * b[1] - a[1] * b[0];
    } else {
        n.component[0] = e1[1] * e2[2] - e1[2] * e2[1];
        n.component[1] = e1[2] * e2[0] - e1[0] * e2[2];
        n.component[2] = e1[0] * e2[1] - e1[1] * e2[0];
    }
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
    const int nonZero = (n.component[0] != 0) + (n.component[1] != 0) + (n.component[2] != 0);
    if (nonZero > 1)
        if (const auto fromIntegers = integerUnitNormal(n)) return fromIntegers;
    std::array<double, 3> out{};
    long double c[3];
    for (int i = 0; i < 3; ++i) {
        const auto approx = approximate(n.component[i], n.exponent[i]);
        if (!approx) return std::nullopt;
        c[i] = *approx;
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
