#pragma once

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>

#include "raytracer/exact.h"
#include "raytracer/scene_number.h"

namespace rt {

// A colour as written in the scene, with the output bytes it maps to. The byte of a channel c
// is int(255 * c) clamped to 0..255, computed from c's exact value (so 0.1 gives 25 and 0.2
// gives 51, where single precision would give 50).
struct Color {
    glm::vec3 value{0.0f};
    glm::dvec3 precise{0.0};  // the doubles nearest to the values written, for shading
    std::array<exact::Rational, 3> exact;  // the values written
    std::array<uint8_t, 3> bytes{0, 0, 0};

    Color() = default;
    explicit Color(const SceneVec3& c);
    explicit Color(glm::vec3 c) : Color(SceneVec3(c.x, c.y, c.z)) {}
};

// What a surface looks like: assignment 3's Phong material (the course's defaults: white
// diffuse, no specular, exponent 1).
class Material {
public:
    explicit Material(const Color& diffuse) : m_diffuse(diffuse) {}
    explicit Material(glm::vec3 diffuse) : m_diffuse(diffuse) {}
    Material(const Color& diffuse, const Color& specular, const SceneNumber& exponent);

    const glm::vec3& getDiffuseColor() const { return m_diffuse.value; }
    const Color& diffuse() const { return m_diffuse; }
    const Color& specular() const { return m_specular; }
    double exponent() const { return m_exponent; }
    // The exponent as written, and whether it is an integer (then the colour is algebraic).
    const exact::Rational& exactExponent() const { return m_exactExponent; }
    bool integerExponent() const { return m_exactExponent.get_den() == 1; }
    // Whether exponent() is the exponent's exact value (not rounded).
    bool exponentIsDouble() const { return m_exponentIsDouble; }
    bool hasSpecular() const {
        return m_specular.precise.x != 0 || m_specular.precise.y != 0 || m_specular.precise.z != 0;
    }

private:
    Color m_diffuse;
    Color m_specular;
    double m_exponent = 1.0;
    exact::Rational m_exactExponent{1};
    bool m_exponentIsDouble = true;
};

}  // namespace rt
