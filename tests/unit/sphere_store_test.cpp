// A SphereStore builds spheres where they stay, in order, across chunks, and destroys them all.
#include <gtest/gtest.h>

#include <vector>

#include "raytracer/material.h"
#include "raytracer/sphere_store.h"

namespace rt {
namespace {

TEST(SphereStore, KeepsSpheresInPlaceAndInOrderAcrossChunks) {
    const Material material(glm::vec3(1.0f));
    SphereStore store;
    EXPECT_TRUE(store.empty());
    const size_t n = 2 * SphereStore::kPerChunk + 3;  // three chunks, the last nearly empty
    std::vector<const Sphere*> built;
    for (size_t i = 0; i < n; ++i)
        built.push_back(&store.emplace_back(glm::dvec3(double(i), -1.0, 0.5), 0.25, &material, Sphere::ShortestDecimals{}));
    ASSERT_EQ(store.size(), n);
    size_t i = 0;
    for (const Sphere& sphere : store) {
        ASSERT_LT(i, n);
        EXPECT_EQ(&sphere, built[i]) << i;  // never moved
        EXPECT_EQ(&store[i], built[i]) << i;
        EXPECT_EQ(sphere.getCenter().x, double(i)) << i;
        ++i;
    }
    EXPECT_EQ(i, n);

    // A move hands over the same spheres; the store moved from is empty.
    SphereStore moved = std::move(store);
    EXPECT_TRUE(store.empty());
    EXPECT_EQ(store.begin(), store.end());
    ASSERT_EQ(moved.size(), n);
    EXPECT_EQ(&moved[n - 1], built[n - 1]);
    moved.clear();
    EXPECT_TRUE(moved.empty());
}

TEST(SphereStore, IsEmptyUntilASphereIsBuilt) {
    const SphereStore store;
    EXPECT_EQ(store.size(), 0u);
    EXPECT_EQ(store.begin(), store.end());
}

}  // namespace
}  // namespace rt
