// decimal_normal.h: the GMP-free normal of a triangle with decimal corners gives exactly the
// roundings GMP gives (the normal truncated, the unit normal as exact::unitVector rounds it),
// or declines.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>

#include "raytracer/decimal_normal.h"
#include "raytracer/exact.h"
#include "raytracer/triangle.h"

namespace rt {
namespace {

SceneNumber parsed(const std::string& text) {
    SceneNumber n;
    EXPECT_EQ(parseSceneNumber(text, n), NumberStatus::Ok) << text;
    return n;
}

// A coordinate as a mesh writes it: a few integer digits and `decimals` decimals.
std::string coordinate(std::mt19937_64& rng, int decimals) {
    std::uniform_int_distribution<long long> digits(-99999999, 99999999);
    const long long v = digits(rng);
    if (decimals == 0) return std::to_string(v);
    long long scale = 1;
    for (int i = 0; i < decimals; ++i) scale *= 10;
    const long long m = v < 0 ? -v : v;
    char text[64];
    std::snprintf(text, sizeof text, "%s%lld.%0*lld", v < 0 ? "-" : "", m / scale, decimals, m % scale);
    return text;
}

struct Corners {
    std::array<ExactValue, 3> exact[3];
    exact::Rational rational[3][3];
};

Corners corners(const std::string (&text)[3][3]) {
    Corners c;
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) {
            const SceneNumber n = parsed(text[k][i]);
            c.exact[k][static_cast<size_t>(i)] = n.exact;
            c.rational[k][i] = exact::toRational(n);
        }
    return c;
}

// Checks the fast results against GMP's; returns whether the fast unit normal decided.
bool agreesWithGmp(const Corners& c) {
    const std::array<ExactValue, 3>* const v[3] = {&c.exact[0], &c.exact[1], &c.exact[2]};
    const auto n = decimalNormal(v);
    EXPECT_TRUE(n.has_value());
    if (!n) return false;
    exact::Rational e1[3], e2[3], normal[3];
    for (int i = 0; i < 3; ++i) {
        e1[i] = c.rational[1][i] - c.rational[0][i];
        e2[i] = c.rational[2][i] - c.rational[0][i];
    }
    normal[0] = e1[1] * e2[2] - e1[2] * e2[1];
    normal[1] = e1[2] * e2[0] - e1[0] * e2[2];
    normal[2] = e1[0] * e2[1] - e1[1] * e2[0];
    const bool zero = normal[0] == 0 && normal[1] == 0 && normal[2] == 0;
    EXPECT_EQ(n->zero(), zero);
    if (const auto rounded = truncatedNormal(*n)) {
        for (int i = 0; i < 3; ++i) EXPECT_EQ((*rounded)[static_cast<size_t>(i)], normal[i].get_d()) << i;
    }
    if (zero) return true;
    const auto unit = truncatedUnitNormal(*n);
    if (!unit) return false;
    const auto expected = exact::unitVector(normal);
    for (size_t i = 0; i < 3; ++i) EXPECT_EQ((*unit)[i], expected[i]) << i;
    return true;
}

TEST(DecimalNormal, RandomDecimalTrianglesRoundAsGmpDoes) {
    std::mt19937_64 rng(6837);
    int decided = 0;
    const int kTriangles = 3000;
    for (int t = 0; t < kTriangles; ++t) {
        const int decimals = t % 9;
        std::string text[3][3];
        for (auto& corner : text)
            for (auto& x : corner) x = coordinate(rng, decimals);
        // Some small triangles (a mesh's), sharing most digits of their first corner.
        if (t % 3 == 0)
            for (int k = 1; k < 3; ++k)
                for (int i = 0; i < 3; ++i)
                    text[k][i] = text[0][i].substr(0, text[0][i].size() - 1) + std::to_string(t % 10);
        decided += agreesWithGmp(corners(text)) ? 1 : 0;
    }
    // The 80-bit approximation settles all but a few percent, exact integer comparisons the
    // rest: none is left to the rational fallback.
    EXPECT_EQ(decided, kTriangles);
}

// A mesh's small triangles (a torus's, six decimals), slivers whose normal is nearly along an
// axis (a component far below the others: tiny unit components), and corners whose axes have
// different powers of ten: the integer path's truncations are GMP's.
TEST(DecimalNormal, MeshSliversAndMixedScalesRoundAsGmpDoes) {
    std::mt19937_64 rng(1106);
    std::uniform_int_distribution<long long> base(-9000000, 9000000), offset(-40000, 40000), tiny(0, 2);
    auto sixDecimals = [](long long v) {
        char text[64];
        const long long m = v < 0 ? -v : v;
        std::snprintf(text, sizeof text, "%s%lld.%06lld", v < 0 ? "-" : "", m / 1000000, m % 1000000);
        return std::string(text);
    };
    for (int t = 0; t < 4000; ++t) {
        std::string text[3][3];
        long long first[3];
        for (int i = 0; i < 3; ++i) first[i] = base(rng);
        for (int k = 0; k < 3; ++k)
            for (int i = 0; i < 3; ++i) {
                // Every fourth triangle is nearly flat along z: its normal nearly (0, 0, 1).
                const long long d = k == 0 ? 0 : (t % 4 == 1 && i == 2) ? (k == 1 ? 1 : -1) * (1 + tiny(rng)) : offset(rng);
                text[k][i] = sixDecimals(first[i] + d);
            }
        // Every fourth has integer x coordinates: that axis's power of ten differs.
        if (t % 4 == 2)
            for (int k = 0; k < 3; ++k) text[k][0] = std::to_string((first[0] + 1000000 * k * (t % 7 + 1)) / 1000000);
        EXPECT_TRUE(agreesWithGmp(corners(text))) << t;
    }
}

TEST(DecimalNormal, AxisAlignedAndIntegerTrianglesAreExact) {
    const std::string square[3][3] = {{"0", "0", "0"}, {"1", "0", "0"}, {"0", "1", "0"}};
    EXPECT_TRUE(agreesWithGmp(corners(square)));
    const std::string tilted[3][3] = {{"0", "0", "0"}, {"3", "0", "0"}, {"0", "4", "5"}};
    agreesWithGmp(corners(tilted));
    const std::string tenths[3][3] = {{"0.1", "0.2", "0.3"}, {"0.4", "0.2", "0.3"}, {"0.1", "0.7", "0.3"}};
    agreesWithGmp(corners(tenths));
    const std::string line[3][3] = {{"0", "0", "0"}, {"1", "1", "1"}, {"2", "2", "2"}};
    EXPECT_TRUE(agreesWithGmp(corners(line)));
}

TEST(DecimalNormal, LongDecimalsAndHugeSpreadsDecline) {
    const std::string longDigits[3][3] = {
        {"0.1234567890123456789012345", "0", "0"}, {"1", "0", "0"}, {"0", "1", "0"}};
    const Corners c = corners(longDigits);
    const std::array<ExactValue, 3>* const v[3] = {&c.exact[0], &c.exact[1], &c.exact[2]};
    EXPECT_FALSE(decimalNormal(v).has_value());
    const std::string spread[3][3] = {{"1e50", "0", "0"}, {"1e-50", "0", "0"}, {"0", "1", "0"}};
    const Corners s = corners(spread);
    const std::array<ExactValue, 3>* const w[3] = {&s.exact[0], &s.exact[1], &s.exact[2]};
    EXPECT_FALSE(decimalNormal(w).has_value());
}

TEST(DecimalNormal, SharedVerticesGiveTheStandaloneTrianglesNormal) {
    const SceneVec3 a(parsed("0.1"), parsed("0.2"), parsed("0.3"));
    const SceneVec3 b(parsed("1.7"), parsed("-0.2"), parsed("0.35"));
    const SceneVec3 c(parsed("0.15"), parsed("0.9"), parsed("-2.5"));
    auto shared = std::make_unique<TriangleVertices>();
    shared->add(c);
    shared->add(a);
    shared->add(b);
    const Triangle alone(a, b, c, nullptr);
    const Triangle indexed(*shared, 1, 2, 0, nullptr);
    const Ray ray({0, 0, 10}, {0, 0, -1});
    Hit hit;
    EXPECT_EQ(alone.normalAt(ray, hit, 0.0f), indexed.normalAt(ray, hit, 0.0f));
    exact::Rational e1[3], e2[3], n[3];
    for (int i = 0; i < 3; ++i) {
        e1[i] = exact::toRational(b[i]) - exact::toRational(a[i]);
        e2[i] = exact::toRational(c[i]) - exact::toRational(a[i]);
    }
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    const auto unit = exact::unitVector(n);
    EXPECT_EQ(alone.normalAt(ray, hit, 0.0f), glm::dvec3(unit[0], unit[1], unit[2]));
}

}  // namespace
}  // namespace rt
