#include "raytracer/shading.h"

#include <cmath>

#include <glm/geometric.hpp>

namespace rt {

namespace {

uint8_t byteOf(double c) {
    const double v = 255.0 * c;
    if (!(v >= 0)) return 0;  // NaN too
    if (v >= 255) return 255;
    return static_cast<uint8_t>(v);
}

}  // namespace

Shader::Shader(const std::vector<DirectionalLight>& lights, const glm::dvec3& ambientLight, bool shadeBack,
               bool specularFix)
    : m_lights(lights),
      m_ambient(lights.empty() ? glm::dvec3(1.0) : ambientLight),
      m_shadeBack(shadeBack),
      m_specularFix(specularFix) {}

std::array<uint8_t, 3> Shader::bytesOf(const glm::dvec3& c) { return {byteOf(c.x), byteOf(c.y), byteOf(c.z)}; }

std::array<uint8_t, 3> Shader::colorBytes(const Material& material, const glm::dvec3& normal,
                                          const glm::dvec3& rayDirection) const {
    if (paintsBlack(rayDirection, normal)) return {0, 0, 0};
    // Flat colours keep their exact bytes (0.1 gives 25, where a double product could not).
    if (m_lights.empty()) return material.diffuse().bytes;
    return bytesOf(color(material, normal, rayDirection));
}

glm::dvec3 Shader::color(const Material& material, const glm::dvec3& normal, const glm::dvec3& rayDirection) const {
    glm::dvec3 n = normal;
    if (backFacing(rayDirection, n)) {
        if (!m_shadeBack) return glm::dvec3(0.0);
        n = -n;
    }
    if (m_lights.empty()) return material.diffuse().precise;
    const glm::dvec3 k = material.diffuse().precise;
    const glm::dvec3 ks = material.specular().precise;
    const bool specular = material.hasSpecular();
    const glm::dvec3 view = -rayDirection;
    glm::dvec3 c = m_ambient * k;
    for (const DirectionalLight& light : m_lights) {
        const double d = glm::dot(n, light.towardLight);
        if (!(d > 0)) continue;  // no diffuse, and (as the course's images show) no highlight
        glm::dvec3 term = d * k;
        if (specular) {
            const glm::dvec3 half = light.towardLight + view;
            const double length = std::sqrt(glm::dot(half, half));
            const double nh = length > 0 ? glm::dot(n, half) / length : 0.0;
            double spec = nh > 0 ? std::pow(nh, material.exponent()) : 0.0;
            if (m_specularFix) spec *= d;
            term += spec * ks;
        }
        c += light.colorValue * term;
    }
    return c;
}

bool Shader::backFacing(const glm::dvec3& rayDirection, const glm::dvec3& normal) {
    return glm::dot(rayDirection, normal) > 0x1p-40;
}

std::array<uint8_t, 3> Shader::normalBytes(const glm::dvec3& n) {
    return {byteOf(std::fabs(n.x)), byteOf(std::fabs(n.y)), byteOf(std::fabs(n.z))};
}

}  // namespace rt
