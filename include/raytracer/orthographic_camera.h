#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "raytracer/camera.h"
#include "raytracer/camera_basis.h"
#include "raytracer/exact.h"
#include "raytracer/scene_number.h"

namespace rt {

// Parallel rays along direction, their origins on a size x size square centred on center.
// The basis: d = normalize(direction), up' = normalize(up - (up.d) d) (Gram-Schmidt),
// horizontal = d x up'; screen point (x, y) starts at center + (x - 1/2) size horizontal +
// (y - 1/2) size up' (CameraBasis). tmin is minus infinity: what lies behind the centre is seen too.
class OrthographicCamera final : public Camera, public exact::RaySource {
public:
    // Throws InvalidCamera if direction is zero, up is parallel to it, size is not
    // positive or a value is not finite.
    OrthographicCamera(const SceneVec3& center, const SceneVec3& direction, const SceneVec3& up,
                       const SceneNumber& size);
    OrthographicCamera(const glm::dvec3& center, const glm::dvec3& direction, const glm::dvec3& up,
                       double size);
    ~OrthographicCamera() override;

    Ray generateRay(glm::vec2 point) override;
    Ray generateRay(const ScreenSample& sample) const override;
    float getTMin() const override;
    glm::dvec3 viewDirection() const override { return m_direction; }
    exact::ExactRay exactRay(const ScreenSample& sample) const override;

    void setArithmetic(const RayArithmetic& arithmetic) override;

    const glm::dvec3& getCenter() const { return m_center; }
    const glm::dvec3& getDirection() const { return m_direction; }
    const glm::dvec3& getUp() const { return m_up; }
    const glm::dvec3& getHorizontal() const { return m_horizontal; }
    double getSize() const { return m_size; }
    const RayContext& context() const { return m_context; }
    const RayContext* parallelRayContext() const override { return &m_context; }

private:
    struct ExactBasis;

    glm::dvec3 m_center;
    glm::dvec3 m_direction;   // unit
    glm::dvec3 m_up;          // unit, orthogonal to direction
    glm::dvec3 m_horizontal;  // direction x up
    double m_size;
    RayContext m_context;
    ParallelRays m_parallel;
    std::unique_ptr<ExactBasis> m_exact;
};

inline Ray OrthographicCamera::generateRay(const ScreenSample& s) const { return parallelRay(m_context, s); }

}  // namespace rt
