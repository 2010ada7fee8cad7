#pragma once
// Floating-point arithmetic that carries a rigorous bound on its own error.
//
// A Bounded value v with error e promises |v - x| <= e, where x is the value exact arithmetic
// on the exact inputs would give. The bounds follow the standard model of IEEE-754 arithmetic,
// fl(a op b) = (a op b)(1 + d) with |d| <= u = 2^-53 (Higham, "Accuracy and Stability of
// Numerical Algorithms", 2nd ed., section 2.2; the gamma(n) notation is section 3.1):
//  - each propagated bound is the first-order-exact expression below plus the rounding of the
//    operation itself (u|result|);
//  - that expression is itself evaluated in floating point (at most 4 roundings), so it is
//    scaled by (1 + 8u), which exceeds (1 + u)^4;
//  - kUnderflowSlack absorbs the absolute error of a result that underflows (gradual underflow
//    errs by at most 2^-1075 absolutely), so the model holds for tiny values too.
// A decision "is x >= 0?" is certain when v - e > 0 or v + e < 0; otherwise it is settled
// exactly (exact.h). That is a filtered predicate as computational geometry uses them.

#include <cmath>

namespace rt {

inline constexpr double kUnitRoundoff = 0x1p-53;
inline constexpr double kUnderflowSlack = 0x1p-1000;

// The correctly rounded square root, as the instruction. (In a translation unit that also
// includes gmpxx.h, GCC 12 stops treating std::sqrt as its builtin and calls libm's, ten
// instructions more per root; the result is the same either way.)
inline double squareRoot(double x) { return __builtin_sqrt(x); }
inline float squareRoot(float x) { return __builtin_sqrtf(x); }

// gamma(n) = n u / (1 - n u): bounds the relative error of n successive roundings.
constexpr double gamma(int n) { return (n * kUnitRoundoff) / (1 - n * kUnitRoundoff); }

// Rounds a computed error bound up past the roundings made while computing it.
constexpr double roundBoundUp(double bound) {
    return bound * (1 + 8 * kUnitRoundoff) + kUnderflowSlack;
}

struct Bounded {
    double value = 0.0;
    double error = 0.0;  // |value - exact| <= error

    // Certainly positive / negative: the sign of the exact value is that of value.
    bool certainlyPositive() const { return value - error > 0; }
    bool certainlyNegative() const { return value + error < 0; }
};

// An exactly known double.
constexpr Bounded exactly(double v) { return {v, 0.0}; }

inline Bounded operator+(Bounded a, Bounded b) {
    const double s = a.value + b.value;
    return {s, roundBoundUp(a.error + b.error + kUnitRoundoff * std::fabs(s))};
}

inline Bounded operator-(Bounded a, Bounded b) {
    const double s = a.value - b.value;
    return {s, roundBoundUp(a.error + b.error + kUnitRoundoff * std::fabs(s))};
}

inline Bounded operator-(Bounded a) { return {-a.value, a.error}; }

inline Bounded operator*(Bounded a, Bounded b) {
    const double p = a.value * b.value;
    // |ab - a'b'| <= |a'||b - b'| + |b'||a - a'| + |a - a'||b - b'|
    return {p, roundBoundUp(std::fabs(a.value) * b.error + std::fabs(b.value) * a.error +
                            a.error * b.error + kUnitRoundoff * std::fabs(p))};
}

// a / b for a divisor certainly away from zero (|b.value| > b.error; the caller checks):
// |a/b - a'/b'| <= (|a - a'| + |q| |b - b'|) / (|b| - |b - b'|), plus the rounding of q.
inline Bounded operator/(Bounded a, Bounded b) {
    const double q = a.value / b.value;
    const double gap = std::fabs(b.value) - b.error;
    return {q, roundBoundUp((a.error + std::fabs(q) * b.error) / gap * (1 + 4 * kUnitRoundoff) +
                            kUnitRoundoff * std::fabs(q))};
}

// sqrt of a value whose exact counterpart is known to be >= 0 (the caller decided it).
// |sqrt(x) - sqrt(x')| <= min(|x - x'| / sqrt(x'), sqrt(|x - x'|)) for x, x' >= 0; a negative
// computed value means the exact one lies in [0, error].
inline Bounded sqrtOfNonNegative(Bounded a) {
    if (a.value <= 0) return {0.0, roundBoundUp(squareRoot(a.error + std::fabs(a.value)))};
    const double s = squareRoot(a.value);
    // e/s is the smaller of the two exactly when e <= s^2 ~ x; either bounds the error, so
    // the second square root is only worth taking when e is large.
    const double propagated = a.error <= a.value ? a.error / s : std::fmin(a.error / s, squareRoot(a.error));
    return {s, roundBoundUp(propagated * (1 + 2 * kUnitRoundoff) + kUnitRoundoff * s)};
}

// Sign of a - b when it can be told from the bounds: -1, +1, or 0 for "too close to tell".
inline int certainSignOfDifference(Bounded a, Bounded b) {
    const Bounded d = a - b;
    if (d.certainlyPositive()) return 1;
    if (d.certainlyNegative()) return -1;
    return 0;
}

}  // namespace rt
