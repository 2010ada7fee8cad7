#include "raytracer/matrix.h"

#include <utility>

namespace rt {

namespace {

exact::Rational rationalOf(double v) {
    exact::Rational q;
    mpq_set_d(q.get_mpq_t(), v);
    return q;
}

}  // namespace

ExactMatrix ExactMatrix::identity() {
    ExactMatrix m;
    for (int i = 0; i < 4; ++i) m.m_rows[i][i] = 1;
    return m;
}

ExactMatrix ExactMatrix::scale(const exact::Rational& x, const exact::Rational& y, const exact::Rational& z) {
    ExactMatrix m = identity();
    m.m_rows[0][0] = x;
    m.m_rows[1][1] = y;
    m.m_rows[2][2] = z;
    return m;
}

ExactMatrix ExactMatrix::translate(const exact::Rational& x, const exact::Rational& y, const exact::Rational& z) {
    ExactMatrix m = identity();
    m.m_rows[0][3] = x;
    m.m_rows[1][3] = y;
    m.m_rows[2][3] = z;
    return m;
}

namespace {

// The rotation by the angle of (sine, cosine) in the plane of axes i and j, turning axis i
// towards axis j: X rotates y towards z, Y rotates z towards x, Z rotates x towards y.
ExactMatrix planeRotation(ExactMatrix m, int i, int j, const exact::Rational& s, const exact::Rational& c) {
    m.at(i, i) = c;
    m.at(i, j) = -s;
    m.at(j, i) = s;
    m.at(j, j) = c;
    return m;
}

}  // namespace

ExactMatrix ExactMatrix::rotateX(double sine, double cosine) {
    return planeRotation(identity(), 1, 2, rationalOf(sine), rationalOf(cosine));
}

ExactMatrix ExactMatrix::rotateY(double sine, double cosine) {
    return planeRotation(identity(), 2, 0, rationalOf(sine), rationalOf(cosine));
}

ExactMatrix ExactMatrix::rotateZ(double sine, double cosine) {
    return planeRotation(identity(), 0, 1, rationalOf(sine), rationalOf(cosine));
}

// Rodrigues' formula, R = c I + s [a]x + (1 - c) a a^T, for a unit axis a.
ExactMatrix ExactMatrix::rotate(const glm::dvec3& unitAxis, double sine, double cosine) {
    ExactMatrix m = identity();
    const exact::Rational s = rationalOf(sine), c = rationalOf(cosine);
    const exact::Rational a[3] = {rationalOf(unitAxis.x), rationalOf(unitAxis.y), rationalOf(unitAxis.z)};
    const exact::Rational t = 1 - c;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m.m_rows[i][j] = t * a[i] * a[j] + (i == j ? c : exact::Rational(0));
    m.m_rows[0][1] -= s * a[2];
    m.m_rows[0][2] += s * a[1];
    m.m_rows[1][0] += s * a[2];
    m.m_rows[1][2] -= s * a[0];
    m.m_rows[2][0] -= s * a[1];
    m.m_rows[2][1] += s * a[0];
    return m;
}

ExactMatrix ExactMatrix::operator*(const ExactMatrix& o) const {
    ExactMatrix r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            exact::Rational sum = 0;
            for (int k = 0; k < 4; ++k)
                if (sgn(m_rows[i][k]) != 0 && sgn(o.m_rows[k][j]) != 0) sum += m_rows[i][k] * o.m_rows[k][j];
            r.m_rows[i][j] = sum;
        }
    return r;
}

std::optional<ExactMatrix> ExactMatrix::inverse() const {
    // Gauss-Jordan elimination, exactly.
    ExactMatrix a = *this, inv = identity();
    for (int col = 0; col < 4; ++col) {
        int pivot = -1;
        for (int row = col; row < 4; ++row)
            if (sgn(a.m_rows[row][col]) != 0) {
                pivot = row;
                break;
            }
        if (pivot < 0) return std::nullopt;
        std::swap(a.m_rows[col], a.m_rows[pivot]);
        std::swap(inv.m_rows[col], inv.m_rows[pivot]);
        const exact::Rational p = a.m_rows[col][col];
        for (int j = 0; j < 4; ++j) {
            a.m_rows[col][j] /= p;
            inv.m_rows[col][j] /= p;
        }
        for (int row = 0; row < 4; ++row) {
            if (row == col || sgn(a.m_rows[row][col]) == 0) continue;
            const exact::Rational f = a.m_rows[row][col];
            for (int j = 0; j < 4; ++j) {
                a.m_rows[row][j] -= f * a.m_rows[col][j];
                inv.m_rows[row][j] -= f * inv.m_rows[col][j];
            }
        }
    }
    return inv;
}

ExactMatrix ExactMatrix::transposed() const {
    ExactMatrix t;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) t.m_rows[i][j] = m_rows[j][i];
    return t;
}

glm::dmat4 ExactMatrix::rounded() const {
    glm::dmat4 m(0.0);
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) m[j][i] = exact::nearestDouble(m_rows[i][j]);
    return m;
}

}  // namespace rt
