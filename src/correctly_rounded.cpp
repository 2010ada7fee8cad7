#include "raytracer/correctly_rounded.h"

#include <mpfr.h>

#include "raytracer/exact.h"

namespace rt {

namespace {

constexpr mpfr_prec_t kBits = 256;

// An MPFR number that frees itself.
struct Big {
    mpfr_t x;
    Big() { mpfr_init2(x, kBits); }
    ~Big() { mpfr_clear(x); }
    Big(const Big&) = delete;
    Big& operator=(const Big&) = delete;
};

// degrees * pi / divisor at kBits, from the exact decimal.
void radians(Big& out, const SceneNumber& degrees, long divisor) {
    const exact::Rational q = exact::toRational(degrees) / divisor;
    Big pi;
    mpfr_const_pi(pi.x, MPFR_RNDN);
    mpfr_set_q(out.x, q.get_mpq_t(), MPFR_RNDN);
    mpfr_mul(out.x, out.x, pi.x, MPFR_RNDN);
}

// Whether q is an integer multiple of 90 (degrees), and which one modulo 4.
bool quarterTurns(const exact::Rational& degrees, long& quarters) {
    const exact::Rational q = degrees / 90;
    if (q.get_den() != 1) return false;
    mpz_class m = q.get_num() % 4;
    if (m < 0) m += 4;
    quarters = m.get_si();
    return true;
}

}  // namespace

double tanOfHalfDegrees(const SceneNumber& degrees) {
    // Half the angle a multiple of 45 degrees: tan is 0 or +-1 exactly (90 has none; the
    // camera refuses an angle of 180).
    const exact::Rational eighths = exact::toRational(degrees) / 90;
    if (eighths.get_den() == 1) {
        mpz_class m = eighths.get_num() % 4;
        if (m < 0) m += 4;
        if (m == 0) return 0.0;
        if (m == 1) return 1.0;
        if (m == 3) return -1.0;
    }
    Big x;
    radians(x, degrees, 360);
    mpfr_tan(x.x, x.x, MPFR_RNDN);
    return mpfr_get_d(x.x, MPFR_RNDN);
}

SineCosine sineCosineOfDegrees(const SceneNumber& degrees) {
    long quarters = 0;
    if (quarterTurns(exact::toRational(degrees), quarters)) {
        static constexpr SineCosine kQuarter[4] = {{0, 1}, {1, 0}, {0, -1}, {-1, 0}};
        return kQuarter[quarters];
    }
    Big x, s, c;
    radians(x, degrees, 180);
    mpfr_sin_cos(s.x, c.x, x.x, MPFR_RNDN);
    return {mpfr_get_d(s.x, MPFR_RNDN), mpfr_get_d(c.x, MPFR_RNDN)};
}

}  // namespace rt
