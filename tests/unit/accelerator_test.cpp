// The accelerators decide the same as each other: a scene seen through the image-plane grid
// (the parallel rays of an orthographic camera) and through the BVH (the same rays, told they
// are not parallel) hits the same object at every pixel, including primitives written as
// README's "Adding a primitive" says: only intersect, boundingBox and normalAt, one of them
// unbounded (an infinite floor), one bounded but no sphere (a square tile).
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "raytracer/group.h"
#include "raytracer/orthographic_camera.h"
#include "raytracer/plane.h"
#include "raytracer/renderer.h"
#include "raytracer/sphere.h"
#include "raytracer/triangle.h"

namespace rt {
namespace {

// z = height everywhere: unbounded, so no accelerator can place it.
class Floor final : public Object3D {
public:
    explicit Floor(double height) : m_height(height) {}
    bool intersect(const Ray& r, Hit& h, float tmin) override {
        if (r.getDirection().z == 0) return false;
        const double t = (m_height - r.getOrigin().z) / r.getDirection().z;
        if (!(t >= tmin) || !(t < h.getT())) return false;
        h.set(t, 0.0, m_material, this, r.pointAtParameter(t));
        return true;
    }
    BoundingBox boundingBox() const override { return BoundingBox::everything(); }
    glm::dvec3 normalAt(const Ray&, const Hit&, float) const override { return {0, 0, 1}; }

private:
    double m_height;
};

// The square |x - cx|, |y - cy| <= half at z = height: bounded, and no sphere.
class Tile final : public Object3D {
public:
    Tile(double cx, double cy, double half, double height) : m_cx(cx), m_cy(cy), m_half(half), m_height(height) {}
    bool intersect(const Ray& r, Hit& h, float tmin) override {
        if (r.getDirection().z == 0) return false;
        const double t = (m_height - r.getOrigin().z) / r.getDirection().z;
        const glm::dvec3 p = r.pointAtParameter(t);
        if (std::fabs(p.x - m_cx) > m_half || std::fabs(p.y - m_cy) > m_half) return false;
        if (!(t >= tmin) || !(t < h.getT())) return false;
        h.set(t, 0.0, m_material, this, p);
        return true;
    }
    BoundingBox boundingBox() const override {
        const double pad = 1e-9;
        return {{m_cx - m_half - pad, m_cy - m_half - pad, m_height - pad},
                {m_cx + m_half + pad, m_cy + m_half + pad, m_height + pad}};
    }
    glm::dvec3 normalAt(const Ray&, const Hit&, float) const override { return {0, 0, 1}; }

private:
    double m_cx, m_cy, m_half, m_height;
};

struct Scene3 {
    Sphere a{glm::dvec3(0.3, -0.2, 0), 1.0, nullptr};
    Sphere b{glm::dvec3(1.1, 1.0, -1), 0.7, nullptr};
    Tile tile{-1.0, -1.0, 0.6, 0.5};
    Triangle triangle{SceneVec3(-1.8, 0.4, 0.2), SceneVec3(-0.4, 1.7, 0.1), SceneVec3(-1.5, 1.8, 0.3), nullptr};
    Floor floor{-2.0};
    Plane wall{SceneVec3(1, 0, 0), SceneNumber(1.7), nullptr};  // x = 1.7, seen edge-on: never hit
    std::vector<Object3D*> all() { return {&a, &b, &tile, &triangle, &floor, &wall}; }
};

TEST(Accelerators, GridAndBvhSeeTheSameObjectAtEveryPixel) {
    for (const float tmin : {-std::numeric_limits<float>::infinity(), -0.5f}) {
        Scene3 scene;
        Group viaGrid(6), viaBvh(6);
        const auto objects = scene.all();
        for (int i = 0; i < 6; ++i) {
            viaGrid.addObject(i, objects[static_cast<size_t>(i)]);
            viaBvh.addObject(i, objects[static_cast<size_t>(i)]);
        }
        const OrthographicCamera camera(glm::dvec3(0, 0, 10), glm::dvec3(0, 0, -1), glm::dvec3(0, 1, 0), 5.0);
        RayContext notParallel = camera.context();
        notParallel.parallel = nullptr;
        notParallel.id = newRayContextId();
        const int n = 96;
        int floorPixels = 0, tilePixels = 0;
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                const ScreenSample s = pixelSample(i, j, n, n);
                const Ray gridRay = camera.generateRay(s);
                const Ray bvhRay(gridRay.getOrigin(), gridRay.getDirection(), notParallel, s);
                Hit g, b;
                const bool hitG = viaGrid.intersect(gridRay, g, tmin);
                const bool hitB = viaBvh.intersect(bvhRay, b, tmin);
                ASSERT_EQ(hitG, hitB) << i << "," << j;
                ASSERT_EQ(g.getObject(), b.getObject()) << "pixel " << i << "," << j << " tmin " << tmin;
                EXPECT_NEAR(g.getT(), b.getT(), 1e-12 * (1 + std::fabs(b.getT())));
                floorPixels += g.getObject() == &scene.floor;
                tilePixels += g.getObject() == &scene.tile;
            }
        }
        // The floor is behind everything else, and seen wherever nothing else is.
        EXPECT_GT(floorPixels, n * n / 3);
        EXPECT_GT(tilePixels, 0);
    }
}

}  // namespace
}  // namespace rt
