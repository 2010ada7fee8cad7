// mesh_triangles.h: a mesh's triangles, made in parallel parts, are the faces in order, each on
// a cache line of its own, with the normal the same triangle gets on its own.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "raytracer/hit.h"
#include "raytracer/mesh_triangles.h"
#include "raytracer/ray.h"

namespace rt {
namespace {

SceneNumber decimal(int64_t significand, int32_t exponent) {
    SceneNumber n;
    const std::string text = std::to_string(significand) + "e" + std::to_string(exponent);
    EXPECT_EQ(parseSceneNumber(text, n), NumberStatus::Ok);
    return n;
}

TEST(MeshTriangles, ManyFacesInOrderAlignedWithTheirOwnNormals) {
    std::mt19937_64 rng(11);
    std::uniform_int_distribution<int64_t> coordinate(-3000000, 3000000);
    TriangleVertices vertices;
    std::vector<SceneVec3> corners;
    const size_t kVertices = 3000;
    for (size_t v = 0; v < kVertices; ++v) {
        corners.emplace_back(decimal(coordinate(rng), -6), decimal(coordinate(rng), -6), decimal(coordinate(rng), -6));
        vertices.add(corners.back());
    }
    // Enough faces for several parts (each at least 16384), one of them degenerate.
    std::vector<std::array<uint32_t, 3>> faces(70000);
    std::uniform_int_distribution<uint32_t> index(0, kVertices - 1);
    for (auto& f : faces) f = {index(rng), index(rng), index(rng)};
    faces[12345] = {7, 7, 9};
    const Material* material = reinterpret_cast<const Material*>(&faces);  // never read
    MeshTriangles mesh(std::move(vertices), faces, material);
    ASSERT_EQ(mesh.size(), faces.size());
    const Ray ray({0, 0, 10}, {0, 0, -1});
    Hit hit;
    for (size_t i = 0; i < faces.size(); i += 7) {
        const Triangle& t = mesh[i];
        EXPECT_EQ(reinterpret_cast<uintptr_t>(&t) % 64, 0u) << i;
        EXPECT_EQ(&t.vertices(), &mesh.vertices());
        for (int k = 0; k < 3; ++k) EXPECT_EQ(t.vertexIndex(k), faces[i][static_cast<size_t>(k)]);
        EXPECT_EQ(t.getMaterial(), material);
        const Triangle alone(corners[faces[i][0]], corners[faces[i][1]], corners[faces[i][2]], material);
        EXPECT_EQ(t.degenerate(), alone.degenerate()) << i;
        EXPECT_EQ(t.normalAt(ray, hit, 0.0f), alone.normalAt(ray, hit, 0.0f)) << i;
    }
    EXPECT_TRUE(mesh[12345].degenerate());
    EXPECT_FALSE(mesh[0].degenerate());
}

// A triangle works its unit normal out when first asked: asked from several threads at once,
// every thread gets the normal the same triangle gives on its own, before and after.
TEST(MeshTriangles, TheUnitNormalAskedFromSeveralThreadsAtOnce) {
    std::mt19937_64 rng(12);
    std::uniform_int_distribution<int64_t> coordinate(-3000000, 3000000);
    TriangleVertices vertices;
    std::vector<SceneVec3> corners;
    const size_t kVertices = 600;
    for (size_t v = 0; v < kVertices; ++v) {
        corners.emplace_back(decimal(coordinate(rng), -6), decimal(coordinate(rng), -6), decimal(coordinate(rng), -6));
        vertices.add(corners.back());
    }
    std::vector<std::array<uint32_t, 3>> faces(20000);
    std::uniform_int_distribution<uint32_t> index(0, kVertices - 1);
    for (auto& f : faces) f = {index(rng), index(rng), index(rng)};
    MeshTriangles mesh(std::move(vertices), faces, nullptr);
    const Ray ray({0, 0, 10}, {0, 0, -1});
    constexpr int kThreads = 4;
    std::vector<std::vector<glm::dvec3>> seen(kThreads, std::vector<glm::dvec3>(faces.size()));
    std::vector<std::thread> threads;
    for (int k = 0; k < kThreads; ++k)
        threads.emplace_back([&, k] {
            Hit hit;
            for (size_t i = 0; i < faces.size(); ++i) seen[static_cast<size_t>(k)][i] = mesh[i].normalAt(ray, hit, 0.0f);
        });
    for (std::thread& t : threads) t.join();
    Hit hit;
    for (size_t i = 0; i < faces.size(); ++i) {
        const Triangle alone(corners[faces[i][0]], corners[faces[i][1]], corners[faces[i][2]], nullptr);
        const glm::dvec3 expected = alone.normalAt(ray, hit, 0.0f);
        for (int k = 0; k < kThreads; ++k) ASSERT_EQ(seen[static_cast<size_t>(k)][i], expected) << i;
        ASSERT_EQ(mesh[i].normalAt(ray, hit, 0.0f), expected) << i;
    }
}

// Degeneracy is exact: corners in a line as decimals (whose doubles are not: 0.1 + 0.2 is not
// 0.3 in doubles) make a degenerate triangle, and corners off the line by far less than the
// doubles' rounding do not.
TEST(MeshTriangles, DegenerateExactlyWhateverTheDoublesSay) {
    auto number = [](const char* text) {
        SceneNumber n;
        EXPECT_EQ(parseSceneNumber(text, n), NumberStatus::Ok);
        return n;
    };
    auto corner = [&](const char* x, const char* y, const char* z) { return SceneVec3(number(x), number(y), number(z)); };
    const SceneVec3 origin = corner("0", "0", "0");
    const SceneVec3 p = corner("0.1", "0.2", "0.3");
    EXPECT_TRUE(Triangle(p, corner("0.2", "0.4", "0.6"), corner("0.3", "0.6", "0.9"), nullptr).degenerate());
    EXPECT_TRUE(Triangle(origin, p, corner("0.7", "1.4", "2.1"), nullptr).degenerate());
    EXPECT_TRUE(Triangle(p, p, corner("1", "2", "3"), nullptr).degenerate());
    EXPECT_FALSE(Triangle(origin, p, corner("0.7", "1.4", "2.1000000000000000000001"), nullptr).degenerate());
    EXPECT_FALSE(Triangle(p, corner("0.2", "0.4", "0.6000000000000001"), corner("0.3", "0.6", "0.9"), nullptr).degenerate());
    EXPECT_FALSE(Triangle(origin, corner("1", "0", "0"), corner("0", "1", "0"), nullptr).degenerate());
}

// Corners whose doubles are subnormal are rounded absolutely, not relatively: 3e-324 and
// 4e-324 both round to 2^-1074, so the doubles of these corners, exactly in a line, are not,
// by far more than a bound relative to the small corner's magnitude allows.
TEST(MeshTriangles, DegenerateExactlyWithSubnormalCorners) {
    auto coordinate = [](int64_t significand, int32_t exponent, double nearest) {
        return SceneNumber(nearest, ExactValue::fromDecimal(significand, exponent));
    };
    const SceneVec3 origin(0.0, 0.0, 0.0);
    const SceneVec3 tiny(coordinate(3, -324, 0x1p-1074), coordinate(4, -324, 0x1p-1074), coordinate(0, 0, 0.0));
    const SceneVec3 large(coordinate(3, 24, 3e24), coordinate(4, 24, 4e24), coordinate(0, 0, 0.0));
    EXPECT_TRUE(Triangle(origin, tiny, large, nullptr).degenerate());
    const SceneVec3 off(coordinate(3, 24, 3e24), coordinate(41, 23, 4.1e24), coordinate(0, 0, 0.0));
    EXPECT_FALSE(Triangle(origin, tiny, off, nullptr).degenerate());
}

TEST(MeshTriangles, AnEmptyMeshHasNoTriangles) {
    const MeshTriangles mesh(TriangleVertices{}, {}, nullptr);
    EXPECT_EQ(mesh.size(), 0u);
}

}  // namespace
}  // namespace rt
