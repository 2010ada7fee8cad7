#pragma once

#include <array>
#include <glm/mat4x4.hpp>

#include "raytracer/exact.h"
#include "raytracer/scene_number.h"

namespace rt {

// A 4x4 matrix of exact rationals, for column vectors (M v), as the course's matrix.C: the
// transforms of a scene are composed exactly, from its decimals and the correctly rounded
// sines and cosines of its angles (correctly_rounded.h), and rounded to double only at the end.
class ExactMatrix {
public:
    static ExactMatrix identity();
    static ExactMatrix scale(const exact::Rational& x, const exact::Rational& y, const exact::Rational& z);
    static ExactMatrix translate(const exact::Rational& x, const exact::Rational& y, const exact::Rational& z);
    // Right-handed rotations by the angle whose sine and cosine are given (rounded doubles).
    static ExactMatrix rotateX(double sine, double cosine);
    static ExactMatrix rotateY(double sine, double cosine);
    static ExactMatrix rotateZ(double sine, double cosine);
    // About a unit axis (a rounded unit vector; the course's formula, which assumes unit length).
    static ExactMatrix rotate(const glm::dvec3& unitAxis, double sine, double cosine);

    const exact::Rational& at(int row, int column) const { return m_rows[row][column]; }
    exact::Rational& at(int row, int column) { return m_rows[row][column]; }

    ExactMatrix operator*(const ExactMatrix& o) const;
    // The inverse, or nothing for a singular matrix.
    std::optional<ExactMatrix> inverse() const;
    ExactMatrix transposed() const;
    // Rounded to the nearest double entry by entry (glm is column-major: [column][row]).
    glm::dmat4 rounded() const;

private:
    std::array<std::array<exact::Rational, 4>, 4> m_rows;
};

}  // namespace rt
