// The virtual interfaces that replaced type tests: flattening (Object3D::appendPrimitives),
// exact duplicates (Object3D::hasSameExactSurface), parallel rays (Camera::parallelRayContext).
#include <gtest/gtest.h>

#include "raytracer/flattening.h"
#include "raytracer/group.h"
#include "raytracer/orthographic_camera.h"
#include "raytracer/perspective_camera.h"
#include "raytracer/plane.h"
#include "raytracer/sphere.h"

namespace rt {
namespace {

SceneNumber number(const char* text) {
    SceneNumber n;
    EXPECT_EQ(parseSceneNumber(text, n), NumberStatus::Ok) << text;
    return n;
}

TEST(Interfaces, FlatteningListsPrimitivesDepthFirstAndSpheresAsSpheres) {
    Sphere a(glm::dvec3(0, 0, 0), 1.0, nullptr);
    Plane p(SceneVec3(0, 0, 1), SceneNumber(0.0), nullptr);
    Sphere b(glm::dvec3(3, 0, 0), 1.0, nullptr);
    Group inner(2), outer(3);
    inner.addObject(0, &p);
    inner.addObject(1, &b);
    outer.addObject(0, &a);
    outer.addObject(1, &inner);  // slot 2 left empty
    const std::vector<Object3D*> roots{&outer};  // expand keeps a reference: it must outlive the walk
    Flattening flattening;
    flattening.expand(roots);
    while (Object3D* object = flattening.next()) object->appendPrimitives(flattening);
    const auto& flat = flattening.primitives();
    ASSERT_EQ(flat.size(), 3u);
    EXPECT_EQ(flat[0].object, &a);
    EXPECT_EQ(flat[0].sphere(), &a);
    EXPECT_EQ(flat[1].object, &p);
    EXPECT_EQ(flat[1].sphere(), nullptr);
    EXPECT_EQ(flat[2].object, &b);
    EXPECT_EQ(flat[2].order, 2u);
    // A flattened group is frozen: its objects now belong to the enclosing structure.
    EXPECT_THROW(inner.addObject(0, &a), std::logic_error);
}

TEST(Interfaces, SameExactSurfaceIsSameSphereHoweverWritten) {
    const Sphere a(SceneVec3(number("1"), number("0"), number("0")), number("2"), nullptr);
    const Sphere b(SceneVec3(number("1.0"), number("-0"), number("0e5")), number("20e-1"), nullptr);
    const Sphere c(SceneVec3(number("1"), number("0"), number("0")), number("2.0000001"), nullptr);
    const Plane p(SceneVec3(0, 0, 1), SceneNumber(0.0), nullptr);
    EXPECT_TRUE(a.hasSameExactSurface(b));
    EXPECT_FALSE(a.hasSameExactSurface(c));
    EXPECT_FALSE(a.hasSameExactSurface(p));
    EXPECT_FALSE(p.hasSameExactSurface(a));
}

TEST(Interfaces, OnlyParallelCamerasOfferTheirContextAndParallelRayMatchesGenerateRay) {
    const OrthographicCamera ortho(glm::dvec3(1, 2, 3), glm::dvec3(0, 0, -1), glm::dvec3(0, 1, 0), 3.0);
    const PerspectiveCamera persp(SceneVec3(0, 0, 5), SceneVec3(0, 0, -1), SceneVec3(0, 1, 0), SceneNumber(30.0));
    EXPECT_EQ(persp.parallelRayContext(), nullptr);
    const RayContext* context = ortho.parallelRayContext();
    ASSERT_NE(context, nullptr);
    ASSERT_NE(context->parallel, nullptr);
    const ScreenSample sample{3, 7, 10};
    const Ray a = ortho.generateRay(sample);
    const Ray b = parallelRay(*context, sample);
    EXPECT_EQ(a.getOrigin(), b.getOrigin());
    EXPECT_EQ(a.getDirection(), b.getDirection());
    EXPECT_EQ(a.planeU(), -4 * (3.0 / 20));  // (2 x - denominator) (size / (2 denominator))
    EXPECT_EQ(b.planeV(), a.planeV());
    EXPECT_EQ(&b.context(), context);
}

}  // namespace
}  // namespace rt
