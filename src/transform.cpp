#include "raytracer/transform.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "raytracer/correctly_rounded.h"
#include "raytracer/hit.h"
#include "raytracer/robust.h"
#include "raytracer/scene_grammar.h"

namespace rt {

Transform::Transform(const ExactMatrix& objectToWorld, Object3D* child) : m_child(child) {
    const auto inverse = objectToWorld.inverse();
    if (!inverse) throw std::invalid_argument("the transform's matrix is singular");
    m_toWorld = objectToWorld.rounded();
    m_toObject = inverse->rounded();
    const glm::dmat4 normal = inverse->transposed().rounded();
    m_normalToWorld = glm::dmat3(normal);
}

namespace {

// tmin along the object-space ray, whose t is scale times the world's.
float objectTMin(float tmin, double scale) {
    return tmin == -std::numeric_limits<float>::infinity() ? tmin : static_cast<float>(tmin * scale);
}

}  // namespace

Ray Transform::objectRay(const Ray& r, double& scale) const {
    const glm::dvec3 o(m_toObject * glm::dvec4(r.getOrigin(), 1.0));
    glm::dvec3 d(m_toObject * glm::dvec4(r.getDirection(), 0.0));
    scale = std::sqrt(glm::dot(d, d));
    return Ray(o, d / scale);
}

bool Transform::intersect(const Ray& r, Hit& h, float tmin) {
    double scale = 0;
    const Ray ray = objectRay(r, scale);
    if (!(scale > 0) || !std::isfinite(scale)) return false;
    Hit inside;
    if (!m_child->intersect(ray, inside, objectTMin(tmin, scale))) return false;
    const double t = inside.getT() / scale;
    if (!(t < h.getT())) return false;
    h.set(t, 0.0, inside.getMaterial(), this, r.pointAtParameter(t));
    return true;
}

glm::dvec3 Transform::normalAt(const Ray& r, const Hit&, float tmin) const {
    // The same intersection again, in object space: only the final hit of a ray asks for it.
    double scale = 0;
    const Ray ray = objectRay(r, scale);
    Hit inside;
    if (!m_child->intersect(ray, inside, objectTMin(tmin, scale)) || !inside.getObject()) return glm::dvec3(0.0);
    const glm::dvec3 n = m_normalToWorld * inside.getObject()->normalAt(ray, inside, objectTMin(tmin, scale));
    const double length = std::sqrt(glm::dot(n, n));
    return length > 0 ? n / length : glm::dvec3(0.0);
}

BoundingBox Transform::boundingBox() const {
    const BoundingBox child = m_child->boundingBox();
    if (child.empty()) return child;
    if (child.unbounded()) return BoundingBox::everything();
    BoundingBox box;
    for (int corner = 0; corner < 8; ++corner) {
        const glm::dvec4 p((corner & 1) ? child.max.x : child.min.x, (corner & 2) ? child.max.y : child.min.y,
                           (corner & 4) ? child.max.z : child.min.z, 1.0);
        const glm::dvec3 q(m_toWorld * p);
        for (int i = 0; i < 3; ++i) {
            box.min[i] = std::min(box.min[i], q[i]);
            box.max[i] = std::max(box.max[i], q[i]);
        }
    }
    // The rounded matrix and products: widen generously, relative to the box's extent.
    const glm::dvec3 extent = box.max - box.min;
    const double pad = 1e-9 * (std::fabs(box.max.x) + std::fabs(box.max.y) + std::fabs(box.max.z) +
                               std::fabs(box.min.x) + std::fabs(box.min.y) + std::fabs(box.min.z) +
                               extent.x + extent.y + extent.z) + 1e-300;
    box.min -= glm::dvec3(pad);
    box.max += glm::dvec3(pad);
    return box;
}

// The scene grammar's rule (scene_grammar.h): the transformations, composed in the course's
// order, then one object.
namespace {

Object3D& parseTransform(SceneParser& in, int depth) {
    const Token keyword = in.tokens().next();
    if (depth + 1 > kMaxGroupNesting)
        in.fail(keyword, "groups nested more than " + std::to_string(kMaxGroupNesting) + " deep");
    in.expectOpen(keyword);
    // The course's order: each transform listed is multiplied on the right, so the last one
    // is applied to the object first; a Matrix is multiplied on the left (COURSE.md 2.2).
    ExactMatrix m = ExactMatrix::identity();
    auto rational = [](const SceneNumber& n) { return exact::toRational(n); };
    for (;;) {
        const Token t = in.tokens().peek();
        if (t.kind != Token::Kind::Word) in.fail(t, std::string("expected a transformation or an object (") + objectKeywordList() + "), found " + describe(t));
        if (t.text == "Scale") {
            const Token kw = in.tokens().next();
            const SceneVec3 v = in.parseVec3(kw);
            m = m * ExactMatrix::scale(rational(v.x), rational(v.y), rational(v.z));
        } else if (t.text == "UniformScale") {
            const Token kw = in.tokens().next();
            const exact::Rational f = rational(in.parseNumber(kw));
            m = m * ExactMatrix::scale(f, f, f);
        } else if (t.text == "Translate") {
            const Token kw = in.tokens().next();
            const SceneVec3 v = in.parseVec3(kw);
            m = m * ExactMatrix::translate(rational(v.x), rational(v.y), rational(v.z));
        } else if (t.text == "XRotate" || t.text == "YRotate" || t.text == "ZRotate") {
            const Token kw = in.tokens().next();
            const SineCosine sc = sineCosineOfDegrees(in.parseNumber(kw, false));
            m = m * (kw.text[0] == 'X'   ? ExactMatrix::rotateX(sc.sine, sc.cosine)
                     : kw.text[0] == 'Y' ? ExactMatrix::rotateY(sc.sine, sc.cosine)
                                         : ExactMatrix::rotateZ(sc.sine, sc.cosine));
        } else if (t.text == "Rotate") {
            const Token kw = in.tokens().next();
            in.expectOpen(kw);
            const Token axisToken = in.tokens().peek();
            const SceneVec3 axis = in.parseVec3(kw);
            const SceneNumber angle = in.parseNumber(kw, false);
            in.expectClose(kw);
            // The axis normalised (COURSE.md section 9, rule 5), rounded once.
            const exact::Rational ax = rational(axis.x), ay = rational(axis.y), az = rational(axis.z);
            const exact::Rational length2 = ax * ax + ay * ay + az * az;
            if (length2 == 0) in.fail(axisToken, "rotation axis must not be zero");
            const exact::Rational axisExact[3] = {ax, ay, az};
            const auto unit = exact::unitVector(axisExact);
            const SineCosine sc = sineCosineOfDegrees(angle);
            m = m * ExactMatrix::rotate(glm::dvec3(unit[0], unit[1], unit[2]), sc.sine, sc.cosine);
        } else if (t.text == "Matrix") {
            const Token kw = in.tokens().next();
            in.expectOpen(kw);
            ExactMatrix given;
            for (int row = 0; row < 4; ++row)
                for (int column = 0; column < 4; ++column) given.at(row, column) = rational(in.parseNumber(kw));
            in.expectClose(kw);
            m = given * m;
        } else {
            break;
        }
    }
    const Token objectKw = in.tokens().peek();
    Object3D* child = in.parseObject(depth);
    if (!child) in.fail(objectKw, std::string("expected a transformation or an object (") + objectKeywordList() + "), found " + describe(objectKw));
    in.expectClose(keyword);
    try {
        in.scene().otherObjects.push_back(std::make_unique<Transform>(m, child));
    } catch (const std::invalid_argument& e) {
        in.fail(keyword, e.what());
    }
    in.scene().backFacesPossible = true;
    return *in.scene().otherObjects.back();
}

}  // namespace

namespace rules {
extern const ObjectRule transform{"Transform",
                                  "transform := Transform { ( Scale V | UniformScale N | Translate V"
                                  " | XRotate N | YRotate N | ZRotate N | Rotate { V N }"
                                  " | Matrix { N x 16 } )* object }",
                                  parseTransform};
}  // namespace rules

}  // namespace rt
