#pragma once

#include <memory>

#include "raytracer/camera.h"
#include "raytracer/camera_basis.h"
#include "raytracer/exact.h"
#include "raytracer/scene_number.h"

namespace rt {

// Rays from center through a virtual screen one unit ahead along d (CameraBasis): screen
// point (x, y) gives the direction normalize(d + (2x - 1) tan(angle/2) horizontal +
// (2y - 1) tan(angle/2) up'), so angle is the full field of view across the screen (the
// longer side of a non-square image, which is the centre crop of the square). tmin is 0:
// what lies behind the centre is not seen (COURSE.md section 4). tan(angle/2) is rounded once,
// correctly, to a double; the rays are exact after that: their direction lies in the field of
// the basis extended by the square root of its squared length.
class PerspectiveCamera final : public Camera, public exact::RaySource {
public:
    // angle in degrees, 0 < angle < 180. Throws InvalidCamera.
    PerspectiveCamera(const SceneVec3& center, const SceneVec3& direction, const SceneVec3& up,
                      const SceneNumber& angleDegrees);
    ~PerspectiveCamera() override;

    Ray generateRay(glm::vec2 point) override;
    Ray generateRay(const ScreenSample& sample) const override;
    // Two rays at a time in SSE2 (the same operations in the same order, each rounded alike).
    void generateRays(const ScreenSample* samples, int n, std::vector<Ray>& out) const override;
    float getTMin() const override { return 0.0f; }
    glm::dvec3 viewDirection() const override { return m_basis->direction; }
    exact::ExactRay exactRay(const ScreenSample& sample) const override;
    std::optional<exact::Vec3> exactViewDirection(const exact::ExactRay& ray) const override;
    void setArithmetic(const RayArithmetic& arithmetic) override;
    std::optional<glm::dvec3> singleViewpoint() const override { return centerDouble(); }

    double tanHalfAngle() const { return m_tanHalf; }
    const RayContext& context() const { return m_context; }
    // Every ray's origin: the centre rounded to doubles, within context().originError.
    const glm::dvec3& centerDouble() const { return m_basis->centerDouble; }

private:
    // normalize(d + a horizontal + c up'), in double.
    glm::dvec3 unitDirection(double a, double c) const;

    std::unique_ptr<CameraBasis> m_basis;
    exact::Rational m_exactTanHalf;
    double m_tanHalf;
    RayContext m_context;
};

}  // namespace rt
