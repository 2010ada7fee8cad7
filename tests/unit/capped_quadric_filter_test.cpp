// A cylinder's or cone's filter (its plain-double stage, then its Bounded one) against the exact
// path: every ray hits exactly when the exact depth says so (misses included, most of them the
// plain stage's); a hit the filter decided carries a bound on t that holds the exact depth; and
// rays the doubles cannot decide (exactly tangent to the side, through a rim or a cone's apex)
// go to the exact path (an infinite bound) and answer as it does.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "raytracer/cone.h"
#include "raytracer/cylinder.h"
#include "raytracer/exact.h"
#include "raytracer/hit.h"
#include "raytracer/orthographic_camera.h"
#include "raytracer/perspective_camera.h"
#include "test_scene_helpers.h"

namespace rt {
namespace {

using test::number;

struct Tally {
    int decided = 0;   // hits the filter settled
    int fallback = 0;  // hits the exact path settled
    int misses = 0;
    double loosest = 0;  // the largest relative bound of a decided hit
};

template <typename CameraType>
void expectAgreesWithExact(CappedQuadric& solid, const CameraType& camera, const ScreenSample& s, Tally& tally) {
    const float tmin = camera.getTMin();
    Hit h;
    const bool hit = solid.intersect(camera.generateRay(s), h, tmin);
    const exact::ExactRay ray = camera.exactRay(s);
    const auto depth = solid.exactDepth(ray, tmin);
    ASSERT_EQ(hit, depth.has_value()) << s.xNumerator << " " << s.yNumerator << " / " << s.denominator;
    if (!hit) {
        ++tally.misses;
        return;
    }
    if (std::isinf(h.getTError())) {
        ++tally.fallback;
        return;
    }
    ++tally.decided;
    tally.loosest = std::max(tally.loosest, h.getTError() / std::fabs(h.getT()));
    const exact::Rational t(h.getT()), e(h.getTError());
    EXPECT_GE(exact::compare(ray, *depth, t - e), 0) << s.xNumerator << " " << s.yNumerator;
    EXPECT_LE(exact::compare(ray, *depth, t + e), 0) << s.xNumerator << " " << s.yNumerator;
}

// Looking down -z at solids along y from (0, 0, 0) to (0, 2, 0) of radius 1, on a grid of step
// 1/16 (the sample (x, y) sees (4 x - 2, 4 y - 1)) that holds the silhouettes x = +-1 (a
// cylinder's; the cone's x = +-(1 - y / 2)), the rims y = 0 and y = 2, and the apex (0, 2).
TEST(CappedQuadricFilter, OrthographicGridAgreesWithTheExactPath) {
    const OrthographicCamera camera(SceneVec3(0, 1, 10), SceneVec3(0, 0, -1), SceneVec3(0, 1, 0), SceneNumber(4.0));
    for (const bool cone : {false, true}) {
        SCOPED_TRACE(cone ? "cone" : "cylinder");
        std::unique_ptr<CappedQuadric> solid;
        if (cone)
            solid = std::make_unique<Cone>(SceneVec3(0, 0, 0), SceneVec3(0, 2, 0), SceneNumber(1.0), nullptr);
        else
            solid = std::make_unique<Cylinder>(SceneVec3(0, 0, 0), SceneVec3(0, 2, 0), SceneNumber(1.0), nullptr);
        Tally tally;
        for (int64_t i = 0; i <= 64; ++i)
            for (int64_t j = 0; j <= 64; ++j) expectAgreesWithExact(*solid, camera, ScreenSample{i, j, 64}, tally);
        EXPECT_GT(tally.decided, 300);
        EXPECT_GT(tally.fallback, 10);
        EXPECT_GT(tally.misses, 1000);
        EXPECT_LT(tally.loosest, 1e-9);
    }
}

// The same ray grazing the side: exactly tangent (a hit the exact path decides), and a hair
// (2^-40 of the screen) inside and outside, where exactness alone can tell.
TEST(CappedQuadricFilter, GrazingRaysAreDecidedExactly) {
    const OrthographicCamera camera(SceneVec3(0, 1, 10), SceneVec3(0, 0, -1), SceneVec3(0, 1, 0), SceneNumber(4.0));
    Cylinder cylinder(SceneVec3(0, 0, 0), SceneVec3(0, 2, 0), SceneNumber(1.0), nullptr);
    const int64_t den = int64_t{1} << 42;  // x = 1 at the sample's 3/4, y = 1 at its 1/2
    Tally tally;
    for (const int64_t offset : {-1, 0, 1})
        expectAgreesWithExact(cylinder, camera, ScreenSample{3 * den / 4 + offset, den / 2, den}, tally);
    EXPECT_EQ(tally.misses, 1);
    EXPECT_GE(tally.fallback, 1);
}

// Rays a hair from the silhouette of solids whose numbers are not doubles (0.1, 0.3), seen from
// 1000 away: there the doubles' roundings (of |w|^2 ~ 10^6 and so on) swamp the discriminant,
// and a bound too small would call a hit a miss (or the other way). Along the row y = 0.5 the
// cylinder's silhouette is x = 0.1 + 0.3 = 0.4 (the sample's 3/5), the cone's
// x = 0.1 + 0.3 (1 - 0.5 / 2) = 0.325 (its 93/160), both exactly; the rays step by 2^-40.
TEST(CappedQuadricFilter, RaysAHairFromTheSilhouetteAgreeWithTheExactPath) {
    const OrthographicCamera camera(SceneVec3(0, 1, 1000), SceneVec3(0, 0, -1), SceneVec3(0, 1, 0), SceneNumber(4.0));
    const SceneVec3 base(number("0.1"), number("0"), number("0")), end(number("0.1"), number("2"), number("0"));
    Cylinder cylinder(base, end, number("0.3"), nullptr);
    Cone cone(base, end, number("0.3"), nullptr);
    const int64_t den = int64_t{1} << 42;  // a step of 4 / den in x
    const struct {
        CappedQuadric* solid;
        int64_t silhouette;
    } cases[] = {{&cylinder, (den * 3) / 5}, {&cone, (den / 32) * 93 / 5}};
    for (const auto& c : cases) {
        Tally tally;
        for (int64_t k = -300; k <= 300; ++k)
            expectAgreesWithExact(*c.solid, camera, ScreenSample{c.silhouette + k, 3 * (den / 8), den}, tally);
        EXPECT_GT(tally.misses, 100);
        EXPECT_GT(tally.decided + tally.fallback, 100);
    }
}

// Slanted solids seen in perspective (an irrational field: the directions are normalised),
// rays through a grid: mostly decided, and each decision the exact one.
TEST(CappedQuadricFilter, PerspectiveRaysAgreeWithTheExactPath) {
    const PerspectiveCamera camera(SceneVec3(3, 2, 9), SceneVec3(-3, -2, -9), SceneVec3(0, 1, 0), SceneNumber(30.0));
    for (const bool cone : {false, true}) {
        SCOPED_TRACE(cone ? "cone" : "cylinder");
        const SceneVec3 base(-0.7, -0.4, 0.3), end(0.6, 0.9, -0.5);
        std::unique_ptr<CappedQuadric> solid;
        if (cone)
            solid = std::make_unique<Cone>(base, end, SceneNumber(0.8), nullptr);
        else
            solid = std::make_unique<Cylinder>(base, end, SceneNumber(0.8), nullptr);
        Tally tally;
        for (int64_t i = 12; i <= 28; i += 2)
            for (int64_t j = 12; j <= 28; j += 2) expectAgreesWithExact(*solid, camera, ScreenSample{i, j, 40}, tally);
        EXPECT_GT(tally.decided, 15) << tally.misses;
        EXPECT_GT(tally.misses, 5) << tally.decided;
        EXPECT_LT(tally.loosest, 1e-9);
    }
}

}  // namespace
}  // namespace rt
