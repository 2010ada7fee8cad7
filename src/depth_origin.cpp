#include "raytracer/depth_origin.h"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace rt {

Bounded roundedRational(const exact::Rational& q) {
    const double d = q.get_d();
    return {d, roundBoundUp(2 * kUnitRoundoff * std::fabs(d))};
}

std::optional<Bounded> roundedInField(const exact::Tower& field, const exact::Number& a) {
    // sum_i a_i prod_{k in i} sqrt(R_k): basis element i is the product of the roots of the
    // levels whose bit is set in i.
    std::vector<Bounded> roots;
    for (int k = 0; k < field.levels(); ++k) {
        const exact::Number& r = field.radicand(k);
        if (!exact::isRational(r) || sgn(r[0]) < 0) return std::nullopt;
        roots.push_back(sqrtOfNonNegative(roundedRational(r[0])));
    }
    Bounded sum = exactly(0.0);
    for (size_t i = 0; i < a.size(); ++i) {
        if (sgn(a[i]) == 0) continue;
        Bounded term = roundedRational(a[i]);
        for (int k = 0; k < field.levels(); ++k)
            if (i & (size_t{1} << k)) term = term * roots[static_cast<size_t>(k)];
        sum = sum + term;
    }
    return sum;
}

DepthOrigin::DepthOrigin(exact::Rational scale, exact::Rational radicand)
    : m_scale(std::move(scale)), m_radicand(std::move(radicand)) {
    if (sgn(m_radicand) <= 0) throw std::invalid_argument("a depth origin needs a positive radicand");
    m_approx = roundedRational(m_scale) * sqrtOfNonNegative(roundedRational(m_radicand));
}

Bounded DepthOrigin::offsetOf(const exact::Rational& q) const {
    if (auto root = exact::rationalSqrt(m_radicand)) return roundedRational(q - m_scale * *root);
    // q - s sqrt(R) in P-bit floating point (GMP's mpf: each operation errs by less than
    // 2^(1-P) of its result, truncating). With a = |q| and b = |s sqrt(R)|, the conversions
    // of q, s and R, the root, the product and the difference err by at most
    // 2^(4-P) (a + b), generously. P doubles until that is below 2^-60 of the result: q
    // differs from the irrational s sqrt(R), so the loop ends (the cap only stops a
    // pathological input from taking forever, and the bound stays rigorous at the cap).
    for (mp_bitcnt_t bits = 256;; bits *= 2) {
        const mpf_class qF(q, bits), sF(m_scale, bits), rF(m_radicand, bits);
        mpf_class root(0, bits), product(0, bits), difference(0, bits);
        mpf_sqrt(root.get_mpf_t(), rF.get_mpf_t());
        mpf_mul(product.get_mpf_t(), sF.get_mpf_t(), root.get_mpf_t());
        mpf_sub(difference.get_mpf_t(), qF.get_mpf_t(), product.get_mpf_t());
        mpf_class magnitude(0, 64);
        mpf_abs(magnitude.get_mpf_t(), qF.get_mpf_t());
        mpf_class b(0, 64);
        mpf_abs(b.get_mpf_t(), product.get_mpf_t());
        magnitude += b;
        mpf_class bound(0, 64);
        mpf_div_2exp(bound.get_mpf_t(), magnitude.get_mpf_t(), bits - 4);
        mpf_class absDifference(0, 64);
        mpf_abs(absDifference.get_mpf_t(), difference.get_mpf_t());
        mpf_class wanted(0, 64);
        mpf_div_2exp(wanted.get_mpf_t(), absDifference.get_mpf_t(), 60);
        if (bound <= wanted || bits >= (mp_bitcnt_t{1} << 16)) {
            const double d = difference.get_d();
            // bound rounded up (get_d truncates), plus the rounding of the difference itself.
            const double e = bound.get_d() * (1 + 4 * kUnitRoundoff) + 2 * kUnitRoundoff * std::fabs(d);
            return {d, roundBoundUp(e)};
        }
    }
}

}  // namespace rt
