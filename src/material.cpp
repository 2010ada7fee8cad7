#include "raytracer/material.h"

#include <algorithm>

#include "raytracer/exact.h"

namespace rt {

namespace {

// int(255 c), clamped: decided on c's exact value, as floor(255 c) of a rational.
uint8_t colorByte(const SceneNumber& c) {
    const exact::Rational scaled = exact::toRational(c) * 255;
    mpz_class floor;
    mpz_fdiv_q(floor.get_mpz_t(), scaled.get_num_mpz_t(), scaled.get_den_mpz_t());
    if (floor < 0) return 0;
    if (floor > 255) return 255;
    return static_cast<uint8_t>(floor.get_si());
}

}  // namespace

Color::Color(const SceneVec3& c)
    : value(static_cast<float>(c.x.value), static_cast<float>(c.y.value),
            static_cast<float>(c.z.value)),
      precise(c.x.value, c.y.value, c.z.value),
      exact{exact::toRational(c.x), exact::toRational(c.y), exact::toRational(c.z)},
      bytes{colorByte(c.x), colorByte(c.y), colorByte(c.z)} {}

Material::Material(const Color& diffuse, const Color& specular, const SceneNumber& exponent)
    : m_diffuse(diffuse), m_specular(specular), m_exponent(exponent.value), m_exactExponent(exact::toRational(exponent)),
      m_exponentIsDouble(exact::Rational(exponent.value) == m_exactExponent) {}

}  // namespace rt
