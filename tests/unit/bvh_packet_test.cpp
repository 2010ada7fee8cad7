// The BVH's walks (wide_bvh.h) cull conservatively: through the packet walk of a camera tile,
// the single-ray float walk and the double walk they fall back to, every ray finds the same
// nearest sphere as testing every sphere in turn. Spheres crowd the view (many overlap, many
// graze a ray); one camera looks straight down an axis, so that tiles across the image's
// centre lines have direction components of both signs and of zero (the fallbacks). Among
// triangles, the leaves hold primitives the float sphere filter does not take.
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <random>
#include <vector>

#include "raytracer/group.h"
#include "raytracer/perspective_camera.h"
#include "raytracer/renderer.h"
#include "raytracer/sphere.h"
#include "raytracer/triangle.h"

namespace rt {
namespace {

struct RandomSpheres {
    std::deque<Sphere> spheres;
    std::deque<Triangle> triangles;
    std::vector<Object3D*> objects;  // in the group's order
    Group group;
    // n objects; with triangles, every third is a small triangle instead of a sphere.
    explicit RandomSpheres(int n, bool withTriangles = false) : group(n) {
        std::mt19937_64 rng(12345);
        std::uniform_real_distribution<double> position(-3.0, 3.0), radius(0.02, 0.4), offset(-0.5, 0.5);
        for (int i = 0; i < n; ++i) {
            if (withTriangles && i % 3 == 2) {
                const glm::dvec3 a(position(rng), position(rng), position(rng));
                const glm::dvec3 b = a + glm::dvec3(offset(rng), offset(rng), offset(rng));
                const glm::dvec3 c = a + glm::dvec3(offset(rng), offset(rng), offset(rng));
                triangles.emplace_back(SceneVec3(a.x, a.y, a.z), SceneVec3(b.x, b.y, b.z), SceneVec3(c.x, c.y, c.z),
                                       nullptr);
                objects.push_back(&triangles.back());
            } else if (i % 5 == 4 && !spheres.empty()) {
                // Every fifth a duplicate of the sphere before: ties go to the earlier.
                spheres.emplace_back(spheres.back().getCenter(), spheres.back().getRadius(), nullptr);
                objects.push_back(&spheres.back());
            } else {
                spheres.emplace_back(glm::dvec3(position(rng), position(rng), position(rng)), radius(rng), nullptr);
                objects.push_back(&spheres.back());
            }
            group.addObject(i, objects.back());
        }
    }
};

// The nearest of all objects, each tested in turn (ties: the earlier, as Object3D::intersect).
const Object3D* nearestOfAll(const std::vector<Object3D*>& objects, const Ray& ray, float tmin) {
    Hit hit;
    for (Object3D* object : objects) object->intersect(ray, hit, tmin);
    return hit.hasHit() ? hit.getObject() : nullptr;
}

void expectSameAsTestingAll(const PerspectiveCamera& camera, int size, bool withTriangles = false) {
    RandomSpheres scene(600, withTriangles);
    const float tmin = camera.getTMin();
    int hits = 0;
    for (int y0 = 0; y0 < size; y0 += 8) {
        for (int x0 = 0; x0 < size; x0 += 8) {
            std::vector<Ray> rays;
            for (int j = y0; j < std::min(size, y0 + 8); ++j)
                for (int i = x0; i < std::min(size, x0 + 8); ++i)
                    rays.push_back(camera.generateRay(pixelSample(i, j, size, size)));
            const int n = static_cast<int>(rays.size());
            const Ray* tile[64];
            Hit packetHits[64];
            bool changed[64];
            for (int k = 0; k < n; ++k) tile[k] = &rays[static_cast<size_t>(k)];
            scene.group.intersectPacket(tile, packetHits, changed, n, tmin);
            for (int k = 0; k < n; ++k) {
                const Object3D* expected = nearestOfAll(scene.objects, rays[static_cast<size_t>(k)], tmin);
                Hit single;
                const bool any = scene.group.intersect(rays[static_cast<size_t>(k)], single, tmin);
                ASSERT_EQ(changed[k], expected != nullptr) << "tile " << x0 << "," << y0 << " ray " << k;
                ASSERT_EQ(packetHits[k].getObject(), expected) << "tile " << x0 << "," << y0 << " ray " << k;
                ASSERT_EQ(any, expected != nullptr);
                ASSERT_EQ(single.getObject(), expected) << "tile " << x0 << "," << y0 << " ray " << k;
                hits += expected != nullptr;
            }
        }
    }
    // Most rays meet a sphere, and some miss them all.
    EXPECT_GT(hits, size * size / 4);
    EXPECT_LT(hits, size * size);
}

TEST(BvhWalks, ObliqueCameraTilesFindTheNearestOfAllSpheres) {
    const PerspectiveCamera camera(SceneVec3(7.3, 5.1, 9.7), SceneVec3(-7, -5, -10), SceneVec3(0.1, 1, 0.05),
                                   SceneNumber(40.0));
    expectSameAsTestingAll(camera, 64);
}

TEST(BvhWalks, ObliqueCameraTilesFindTheNearestOfSpheresAndTriangles) {
    const PerspectiveCamera camera(SceneVec3(7.3, 5.1, 9.7), SceneVec3(-7, -5, -10), SceneVec3(0.1, 1, 0.05),
                                   SceneNumber(40.0));
    expectSameAsTestingAll(camera, 61, true);
    expectSameAsTestingAll(camera, 64, true);
}

TEST(BvhWalks, AxisAlignedCameraTilesFindTheNearestOfAllSpheres) {
    // Odd size: the centre column and row have direction components exactly 0; at an even
    // size the tiles across them have components of both signs.
    const PerspectiveCamera camera(SceneVec3(0, 0, 12), SceneVec3(0, 0, -1), SceneVec3(0, 1, 0), SceneNumber(35.0));
    expectSameAsTestingAll(camera, 61);
    expectSameAsTestingAll(camera, 64);
    const PerspectiveCamera inside(SceneVec3(0.05, -0.1, 0.2), SceneVec3(0, 0, -1), SceneVec3(0, 1, 0),
                                   SceneNumber(90.0));
    expectSameAsTestingAll(inside, 64);
}

}  // namespace
}  // namespace rt
