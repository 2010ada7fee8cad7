#pragma once

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>
#include <map>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "raytracer/exact_shading.h"
#include "raytracer/hit.h"
#include "raytracer/light.h"
#include "raytracer/material.h"
#include "raytracer/ray.h"
#include "raytracer/robust.h"

namespace rt {

class Object3D;

// A hit as exact arithmetic knows it, worked out only when a shading decision needs it: the
// exact ray, depth and (unnormalised) normal of the object's exactDepth and exactNormal.
class LazyExactHit {
public:
    LazyExactHit(const Ray& ray, const Hit& hit, float tmin) : m_ray(ray), m_hit(hit), m_tmin(tmin) {}
    // Whether the ray's decisions are exact (the exact method, an exact source).
    bool exactRay() const;
    // Whether the hit's shading is decided exactly: an exact ray, and the object bounds its
    // normal's error (then it has an exact normal too).
    bool exactShading() const;
    // That bound (Object3D::normalError), after exactShading().
    double normalError() const { return m_normalError; }
    // Null if the object cannot say (or the ray is not exact).
    const exact::ExactHit* hit();
    const exact::Vec3* normal();

private:
    void build();
    const Ray& m_ray;
    const Hit& m_hit;
    float m_tmin;
    bool m_built = false;
    mutable bool m_checked = false;
    mutable bool m_exact = false;
    mutable double m_normalError = 0.0;
    std::optional<exact::ExactHit> m_exactHit;
    std::optional<exact::NormalVector> m_normal;
};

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
//
// For rays whose decisions are exact (the exact method with an exact source), every byte and
// the back-face test are exact: each is computed in Bounded arithmetic first (robust.h), from
// the normal's error bound (Object3D::normalError), and only where that bound cannot settle
// it, exactly (exact_shading.h) from the object's exact normal. An object without one (inside
// a Transform today) is shaded from its doubles as they are.
class Shader {
public:
    Shader(const std::vector<DirectionalLight>& lights, const Color& ambientLight, bool shadeBack,
           bool specularFix = false);

    // Whether the colour depends on the normal at all (it does not for flat colours of
    // front faces only, which a scene of spheres under an orthographic camera always shows).
    bool needsNormal(bool backFacesPossible) const { return !m_lights.empty() || backFacesPossible; }
    // Without lights a front face shows its diffuse colour as written.
    bool isFlat() const { return m_lights.empty(); }

    // The colour before quantisation, from doubles (normal: normalAt's unit normal).
    glm::dvec3 color(const Material& material, const glm::dvec3& normal, const glm::dvec3& rayDirection) const;
    // The bytes of a hit's colour (normal: normalAt's), exact for exact rays.
    std::array<uint8_t, 3> colorBytes(const Ray& ray, const Hit& hit, const glm::dvec3& normal, float tmin) const;
    // The same, sharing the hit's exact state with the other images of the pixel.
    std::array<uint8_t, 3> colorBytes(const Ray& ray, const Hit& hit, const glm::dvec3& normal,
                                      LazyExactHit& exactHit) const;
    static std::array<uint8_t, 3> bytesOf(const glm::dvec3& c);
    // The colour of a hit when no normal is needed: the material's own bytes (exact).
    static const std::array<uint8_t, 3>& flatBytes(const Material& material) { return material.diffuse().bytes; }

    // Whether a hit is back-facing: dot(ray direction, N) > 0, strictly (an edge-on hit is
    // front-facing). Exact for exact rays; for others, a dot within 2^-40 of 0 counts as
    // edge-on (their unit vectors are rounded).
    bool backFacing(const Ray& ray, const Hit& hit, const glm::dvec3& normal, LazyExactHit& exactHit) const;
    static bool backFacing(const glm::dvec3& rayDirection, const glm::dvec3& normal);
    // Whether the hit shows black: back-facing, and back faces are not shaded.
    bool paintsBlack(const Ray& ray, const Hit& hit, const glm::dvec3& normal, LazyExactHit& exactHit) const {
        return !m_shadeBack && backFacing(ray, hit, normal, exactHit);
    }

    // The normals image: (|n_x|, |n_y|, |n_z|) of the unit normal, as bytes; exact for exact
    // rays: floor(255 |n_i| / |n|) of the exact normal.
    std::array<uint8_t, 3> normalBytes(const Ray& ray, const Hit& hit, const glm::dvec3& normal, float tmin) const;
    std::array<uint8_t, 3> normalBytes(const Ray& ray, const Hit& hit, const glm::dvec3& normal,
                                       LazyExactHit& exactHit) const;
    static std::array<uint8_t, 3> normalBytes(const glm::dvec3& normal);

    // The colour of a hit exactly (facing: whether it is shaded as a back face, normal
    // flipped), for decisions made on the colour before quantisation (fog); nullopt if the
    // hit has no exact normal.
    std::optional<ExactColor> exactColorOf(const Material& material, LazyExactHit& exactHit, bool flipped) const;
    // The colour in Bounded arithmetic, for the filter (normal: facing as shaded, with its
    // error bound per component; nullopt where a sign the model needs cannot be told).
    // ambientOnly, if given, receives for each channel whether no light adds to it (then it
    // is ambient * kd exactly, and ambientBytes gives its exact byte).
    std::optional<std::array<Bounded, 3>> boundedColor(const Material& material, const glm::dvec3& normal,
                                                       double normalError, const glm::dvec3& rayDirection,
                                                       double directionError,
                                                       std::array<bool, 3>* ambientOnly = nullptr) const;
    // floor(255 ambient kd) of each channel, clamped, exactly.
    std::array<uint8_t, 3> ambientBytes(const Material& material) const;
    // The colour of a hit as the filter sees it: black, flat or shaded, with its bound, or
    // nullopt where it cannot say. flipped receives whether the hit is shaded as a back face,
    // black whether it shows black.
    std::optional<std::array<Bounded, 3>> filteredSurface(const Ray& ray, const Hit& hit, const glm::dvec3& normal,
                                                          LazyExactHit& exactHit, bool& flipped, bool& black,
                                                          std::array<bool, 3>* ambientOnly = nullptr) const;

private:
    struct LightData {
        glm::dvec3 towardLight;  // -direction / |direction|, within towardError per component
        double towardError;
        glm::dvec3 color;        // nearest doubles
        double towardNorm1;      // |towardLight|_1, rounded up
        glm::dvec3 absColor;
    };
    std::optional<std::array<Bounded, 3>> quickBoundedColor(const Material& material, const glm::dvec3& normal,
                                                            double normalError, const glm::dvec3& rayDirection,
                                                            double directionError, std::array<bool, 3>* ambientOnly) const;
    std::vector<DirectionalLight> m_lights;
    std::vector<LightData> m_lightData;
    double m_maxTowardError = 0.0;  // the largest towardError
    double m_maxTowardNorm1 = 0.0;  // the largest towardNorm1
    glm::dvec3 m_ambient;
    ExactShadingModel m_exact;
    bool m_shadeBack;
    bool m_specularFix;
    // Bytes decided exactly for objects whose normal is constant (a plane, a triangle), where
    // a colour or normal byte on a boundary would otherwise be decided at every pixel again.
    mutable std::mutex m_cacheMutex;
    mutable std::map<std::pair<const Object3D*, bool>, std::array<uint8_t, 3>> m_colorCache;
    mutable std::map<const Object3D*, std::array<uint8_t, 3>> m_normalCache;
};

}  // namespace rt
