#pragma once

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "raytracer/light.h"
#include "raytracer/material.h"

namespace rt {

// Between intersection and film: what colour a hit shows. Assignment 3's Blinn-Phong model,
// as the course computes it (assignment 2's diffuse model is its special case ks = 0):
//   c = ambient * kd + sum over lights of light * (kd max(N.L, 0) + ks spec),
//   spec = max(N.H, 0)^exponent with H = normalize(L + V), V = -(ray direction),
// componentwise, with spec = 0 wherever N.L <= 0; with the "specular lobe fix" spec is also
// multiplied by max(N.L, 0). Truncated to bytes at the end only (int(255 c), clamped): nothing
// is clamped before. A scene without lights has ambient 1, so it shows its flat diffuse
// colours (the assignment-1 pictures). A back-facing hit (dot(ray direction, N) > 0,
// strictly) is black unless back faces are shaded, and then with the normal flipped
// (COURSE.md section 6).
class Shader {
public:
    Shader(const std::vector<DirectionalLight>& lights, const glm::dvec3& ambientLight, bool shadeBack,
           bool specularFix = false);

    // Whether the colour depends on the normal at all (it does not for flat colours of
    // front faces only, which a scene of spheres under an orthographic camera always shows).
    bool needsNormal(bool backFacesPossible) const { return !m_lights.empty() || backFacesPossible; }
    // Without lights a front face shows its diffuse colour as written.
    bool isFlat() const { return m_lights.empty(); }

    // The colour before quantisation, and its bytes.
    glm::dvec3 color(const Material& material, const glm::dvec3& normal, const glm::dvec3& rayDirection) const;
    std::array<uint8_t, 3> colorBytes(const Material& material, const glm::dvec3& normal,
                                      const glm::dvec3& rayDirection) const;
    static std::array<uint8_t, 3> bytesOf(const glm::dvec3& c);
    // The colour of a hit when no normal is needed: the material's own bytes (exact).
    static const std::array<uint8_t, 3>& flatBytes(const Material& material) { return material.diffuse().bytes; }

    // Whether a hit is back-facing: dot(ray direction, N) > 0, strictly. An edge-on hit (a
    // tangent ray: exactly 0) is front-facing; the unit vectors are rounded, so a dot within
    // 2^-40 of 0 counts as edge-on (a true back face that close is not told from one).
    static bool backFacing(const glm::dvec3& rayDirection, const glm::dvec3& normal);
    // Whether the hit shows black: back-facing, and back faces are not shaded.
    bool paintsBlack(const glm::dvec3& rayDirection, const glm::dvec3& normal) const {
        return !m_shadeBack && backFacing(rayDirection, normal);
    }

    // The normals image: (|n_x|, |n_y|, |n_z|) of the unit normal, as bytes.
    static std::array<uint8_t, 3> normalBytes(const glm::dvec3& normal);

private:
    std::vector<DirectionalLight> m_lights;
    glm::dvec3 m_ambient;
    bool m_shadeBack;
    bool m_specularFix;
};

}  // namespace rt
