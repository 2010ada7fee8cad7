#include "raytracer/transform.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "raytracer/correctly_rounded.h"
#include "raytracer/depth_order.h"
#include "raytracer/exact_normal.h"
#include "raytracer/flattening.h"
#include "raytracer/hit.h"
#include "raytracer/robust.h"
#include "raytracer/scene_grammar.h"

namespace rt {

Transform::Transform(const ExactMatrix& objectToWorld, Object3D* child) : m_child(child), m_frame(objectToWorld) {}

Transform::~Transform() = default;

bool Transform::intersect(const Ray& r, Hit& h, float tmin) { return m_frame.intersect(*m_child, *this, r, h, tmin); }

namespace {

// An exactly known ray handed out as it is (for the child's decisions in exactDepth).
class FixedSource final : public exact::RaySource {
public:
    explicit FixedSource(const exact::ExactRay& ray) : m_ray(ray) {}
    exact::ExactRay exactRay(const ScreenSample&) const override { return m_ray; }

private:
    const exact::ExactRay& m_ray;
};

}  // namespace

std::optional<exact::Depth> Transform::exactDepth(const exact::ExactRay& worldRay, float tmin) const {
    const exact::ExactRay ray = toObject(worldRay);
    const Object3D* primitive = nearestPrimitive(ray, tmin);
    if (!primitive) return std::nullopt;
    return primitive->exactDepth(ray, tmin);
}

const Object3D* Transform::nearestPrimitive(const exact::ExactRay& ray, float tmin) const {
    // Which of the child's primitives is the nearest (for a group, one of many) is the child's
    // own decision, made on the exact object-space ray rounded to doubles with the bounds of
    // that rounding (filtered, and exactly where they cannot tell); its depth is then exact.
    const FixedSource source(ray);
    RayContext context;
    context.arithmetic.exact = true;
    context.exactSource = &source;
    context.unitDirection = false;
    glm::dvec3 o, d;
    double originError = 0, directionError = 0;
    for (int i = 0; i < 3; ++i) {
        double e = 0;
        o[i] = exact::approximateWithin(ray.field, ray.origin()[i], e);
        originError = std::max(originError, e);
        d[i] = exact::approximateWithin(ray.field, ray.direction()[i], e);
        directionError = std::max(directionError, e);
    }
    if (!isFinite(o) || !isFinite(d)) return nullptr;
    context.originError = originError;
    context.directionError = directionError;
    const Ray rounded(o, d, context, ScreenSample{});
    Hit hit;
    if (!m_child->intersect(rounded, hit, tmin)) return nullptr;
    return hit.getObject();
}

std::optional<exact::NormalVector> Transform::exactNormal(const exact::ExactRay& worldRay, const exact::ExactHit& hit,
                                                          float tmin) const {
    const exact::ExactRay ray = toObject(worldRay);
    const Object3D* primitive = nearestPrimitive(ray, tmin);
    if (!primitive) return std::nullopt;
    return m_frame.exactNormal(*primitive, ray, hit, tmin);
}

double Transform::normalError(const Ray& r, const Hit& hit, float tmin) const {
    return m_frame.normalError(*m_child, *this, r, hit, tmin);
}

glm::dvec3 Transform::normalAt(const Ray& r, const Hit& hit, float tmin) const {
    return m_frame.normalAt(*m_child, *this, r, hit, tmin);
}

BoundingBox Transform::boundingBox() const { return m_frame.worldBox(m_child->boundingBox()); }

void Transform::appendPrimitives(Flattening& into) {
    std::call_once(m_flattenOnce, [this] { flattenBelow(m_frame, *this); });
    for (TransformedPrimitive& primitive : m_flattened) into.addPrimitive(primitive);
}

void Transform::flattenBelow(const TransformFrame& frame, Transform& owner) const {
    // The child's own depth-first flattening (groups expand, each primitive adds itself), but
    // a transform met on the way is flattened here too, through its frame composed with this
    // one: in the order met, so that the primitives keep their depth-first order.
    Flattening below;
    const std::vector<Object3D*> child{m_child};
    below.expand(child);
    size_t taken = 0;
    while (Object3D* object = below.next()) {
        if (const auto* inner = dynamic_cast<const Transform*>(object)) {
            const TransformFrame& composed = owner.m_frames.emplace_back(frame, inner->m_frame);
            inner->flattenBelow(composed, owner);
            continue;
        }
        object->appendPrimitives(below);
        std::vector<FlatPrimitive>& found = below.primitives();
        for (; taken < found.size(); ++taken) owner.m_flattened.emplace_back(frame, found[taken]);
    }
}

bool Transform::showsNoBackFaces(const Viewpoint& above) const {
    // Under a camera whose nearer root counts, a transformed sphere's shading keeps its normal
    // (as it always has): only a single viewpoint is taken into object space.
    if (above.nearerRootCounts || !above.worldRay || !m_child) return false;
    // This frame composed with those above, as the flattening composes them. Facing survives
    // the matrix: with d' = M^-1 d and n = (M^-1)^T n', d.n = d'.n'.
    std::optional<TransformFrame> composed;
    const TransformFrame& frame = above.frame ? composed.emplace(*above.frame, m_frame) : m_frame;
    if (!frame.wellConditioned()) return false;
    TransformFrame::ObjectSpace space;
    const Ray inside = frame.objectRay(*above.worldRay, space);
    Viewpoint below;
    below.origin = inside.getOrigin();
    below.originError = space.context.originError;
    below.frame = &frame;
    below.worldRay = above.worldRay;
    return m_child->showsNoBackFaces(below);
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
    // Whether its child shows back faces is the child's to say (a sphere's, back_faces.h).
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
