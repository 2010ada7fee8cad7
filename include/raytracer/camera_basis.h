#pragma once

#include <glm/vec3.hpp>
#include <stdexcept>
#include <string>

#include "raytracer/exact.h"
#include "raytracer/scene_number.h"

namespace rt {

// Which input made a camera invalid, so the parser can point at it.
class InvalidCamera : public std::invalid_argument {
public:
    enum class Field { Center, Direction, Up, Size, Angle };
    InvalidCamera(Field field, const std::string& message)
        : std::invalid_argument(message), m_field(field) {}
    Field field() const { return m_field; }

private:
    Field m_field;
};

// The orthonormal frame every camera of the course builds from its center, direction and up:
// d = normalize(direction), up' = normalize(up - (up.d) d) (Gram-Schmidt), horizontal = d x up'.
// Exactly, with D, U as written (rationals): delta = D.D, U' = U - (U.D / delta) D,
// lambda = U'.U', H = D x U'; then d = D / sqrt(delta), up' = U' / sqrt(lambda) and
// horizontal = H / (sqrt(delta) sqrt(lambda)) have coordinates in the field
// K = Q(sqrt(delta), sqrt(lambda)), with a level only for a root that is not rational (an
// axis-aligned camera's field is Q itself, where exact arithmetic is cheapest).
// Also the double basis the fast path uses: the exact one evaluated at 512 bits and rounded
// (Gram-Schmidt in double cancels when up is nearly parallel to direction), with a bound on
// its distance from the exact one.
struct CameraBasis {
    // Throws InvalidCamera if a coordinate is out of range, direction is zero or up is
    // parallel to it.
    CameraBasis(const SceneVec3& center, const SceneVec3& direction, const SceneVec3& up);

    // Exact.
    exact::Rational center[3];
    exact::Rational delta;   // D.D
    exact::Rational lambda;  // U'.U'
    exact::Tower field;
    // The centre and the unit basis, as coordinates in the field: axisU = horizontal,
    // axisV = up', direction = d.
    exact::PlaneFrame frame;

    // Rounded.
    glm::dvec3 centerDouble;
    glm::dvec3 direction;   // unit
    glm::dvec3 up;          // unit, orthogonal to direction
    glm::dvec3 horizontal;  // direction x up
    double basisError;      // per component, of direction, up and horizontal
    double directionError;  // per component, of direction alone
};

}  // namespace rt
