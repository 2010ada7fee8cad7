// A Transform in a group flattens into its primitives, each seen through the composed frames
// of the transforms above it (transformed_primitive.h, transform_frame.h): the same hits as
// the transform intersected on its own, ties in depth-first order, world boxes that hold
// the transformed primitive, and the flattening made once.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "raytracer/group.h"
#include "raytracer/renderer.h"
#include "raytracer/scene_parser.h"
#include "raytracer/sphere.h"
#include "raytracer/transform.h"
#include "test_scene_helpers.h"

namespace rt {
namespace {

using test::green;
using test::kNoTMin;
using test::number;
using test::red;

const TransformedPrimitive* flattenedHit(const Hit& h) { return dynamic_cast<const TransformedPrimitive*>(h.getObject()); }

TEST(TransformedPrimitive, AGroupHoldsTheTransformsPrimitives) {
    Sphere a({0, 0, 0}, 1.0, &red);
    Sphere b({3, 0, 0}, 1.0, &green);
    Group inner(2);
    inner.addObject(0, &a);
    inner.addObject(1, &b);
    Transform t(ExactMatrix::translate(0, 0, -5), &inner);
    Group root(1);
    root.addObject(0, &t);
    for (const double x : {0.0, 3.0}) {
        const Ray ray({x, 0, 10}, {0, 0, -1});
        Hit flat;
        ASSERT_TRUE(root.intersect(ray, flat, 0.0f));
        const TransformedPrimitive* p = flattenedHit(flat);
        ASSERT_NE(p, nullptr);
        EXPECT_EQ(&p->primitive(), x == 0 ? &a : &b);
        EXPECT_EQ(flat.getMaterial(), x == 0 ? &red : &green);
        EXPECT_EQ(flat.getT(), 14.0);
        // The transform on its own: the same t, its own hit.
        Hit alone;
        ASSERT_TRUE(t.intersect(ray, alone, 0.0f));
        EXPECT_EQ(alone.getObject(), &t);
        EXPECT_EQ(alone.getT(), flat.getT());
        EXPECT_EQ(p->normalAt(ray, flat, 0.0f), glm::dvec3(0, 0, 1));
    }
    Hit miss;
    EXPECT_FALSE(root.intersect(Ray({1.5, 0, 10}, {0, 0, -1}), miss, 0.0f));
}

TEST(TransformedPrimitive, NestedTransformsComposeInTheCourseOrder) {
    // Translate then (inside) Scale 2 1 1: the unit sphere becomes an ellipsoid at z = -5 of
    // half-width 2 along x; seen along -x from x = 10, it is met at x = 2, t = 8.
    Sphere s({0, 0, 0}, 1.0, &red);
    Transform scaled(ExactMatrix::scale(2, 1, 1), &s);
    Transform moved(ExactMatrix::translate(0, 0, -5), &scaled);
    Group root(1);
    root.addObject(0, &moved);
    Hit h;
    ASSERT_TRUE(root.intersect(Ray({10, 0, -5}, {-1, 0, 0}), h, 0.0f));
    ASSERT_NE(flattenedHit(h), nullptr);
    EXPECT_EQ(&flattenedHit(h)->primitive(), &s);
    EXPECT_EQ(h.getT(), 8.0);
    EXPECT_EQ(h.getIntersectionPoint(), glm::dvec3(2, 0, -5));
    // Outside the ellipsoid's y half-width of 1, but inside a sphere of radius 2 there.
    Hit miss;
    EXPECT_FALSE(root.intersect(Ray({10, 1.5, -5}, {-1, 0, 0}), miss, 0.0f));
    // Its box is the ellipsoid's: 2 by 1 by 1 about (0, 0, -5), widened only slightly.
    const BoundingBox box = flattenedHit(h)->boundingBox();
    EXPECT_NEAR(box.min.x, -2, 1e-6);
    EXPECT_NEAR(box.max.y, 1, 1e-6);
    EXPECT_NEAR(box.min.z, -6, 1e-6);
    EXPECT_LE(box.min.x, -2.0);
    EXPECT_GE(box.max.y, 1.0);
}

TEST(TransformedPrimitive, TheFlatteningIsMadeOnceForEveryGroupThatHoldsIt) {
    Sphere s({0, 0, 0}, 1.0, &red);
    Transform t(ExactMatrix::translate(0, 0, -5), &s);
    Group first(1), second(1);
    first.addObject(0, &t);
    second.addObject(0, &t);
    Hit a, b;
    const Ray ray({0, 0, 0}, {0, 0, -1});
    ASSERT_TRUE(first.intersect(ray, a, 0.0f));
    ASSERT_TRUE(second.intersect(ray, b, 0.0f));
    EXPECT_NE(flattenedHit(a), nullptr);
    EXPECT_EQ(a.getObject(), b.getObject());
    EXPECT_EQ(a.getT(), 4.0);
}

TEST(TransformedPrimitive, GroupsBuiltOnThreadsAtOnceShareOneFlattening) {
    // Many groups hold one transform and build at the same time: each must see the one list
    // it made (std::call_once), complete, none a second copy nor a half-made one.
    std::deque<Sphere> spheres;  // (neither a sphere nor a group moves)
    for (int k = 0; k < 64; ++k) spheres.emplace_back(SceneVec3{3.0 * k, 0.0, 0.0}, 1.0, &red);
    Group inner(64);
    for (int k = 0; k < 64; ++k) inner.addObject(k, &spheres[static_cast<size_t>(k)]);
    Transform t(ExactMatrix::translate(0, 0, -5), &inner);
    constexpr int kGroups = 8;
    std::deque<Group> groups;
    for (int g = 0; g < kGroups; ++g) groups.emplace_back(1).addObject(0, &t);
    std::vector<std::thread> threads;
    for (Group& group : groups) threads.emplace_back([&group] { group.build(); });
    for (std::thread& thread : threads) thread.join();
    for (const int k : {0, 31, 63}) {
        const Ray ray({3.0 * k, 0, 0}, {0, 0, -1});
        const Object3D* first = nullptr;
        for (Group& group : groups) {
            Hit h;
            ASSERT_TRUE(group.intersect(ray, h, 0.0f)) << k;
            ASSERT_NE(flattenedHit(h), nullptr);
            EXPECT_EQ(&flattenedHit(h)->primitive(), &spheres[static_cast<size_t>(k)]);
            if (!first) first = h.getObject();
            EXPECT_EQ(h.getObject(), first);
            EXPECT_EQ(h.getT(), 4.0);
        }
    }
}

TEST(TransformedPrimitive, TheSameSurfaceThroughTheSameFrame) {
    Sphere a({0, 0, 0}, 1.0, &red);
    Sphere twin({0, 0, 0}, 1.0, &green);
    Sphere other({0, 0, 0}, 2.0, &green);
    const TransformFrame frame(ExactMatrix::scale(1, 2, 3));
    const TransformFrame copy(ExactMatrix::scale(1, 2, 3));
    EXPECT_TRUE(TransformedPrimitive(frame, FlatPrimitive{&a, 0, true}).hasSameExactSurface(TransformedPrimitive(frame, FlatPrimitive{&twin, 0, true})));
    EXPECT_FALSE(TransformedPrimitive(frame, FlatPrimitive{&a, 0, true}).hasSameExactSurface(TransformedPrimitive(frame, FlatPrimitive{&other, 0, true})));
    // Another frame: false is always safe (the exact depths decide).
    EXPECT_FALSE(TransformedPrimitive(frame, FlatPrimitive{&a, 0, true}).hasSameExactSurface(TransformedPrimitive(copy, FlatPrimitive{&twin, 0, true})));
    EXPECT_FALSE(TransformedPrimitive(frame, FlatPrimitive{&a, 0, true}).hasSameExactSurface(a));
}

// A sphere seen through a random affine matrix whose entries are about 10^(trial % 9 - 4);
// nothing when the matrix is singular.
struct RandomEllipsoid {
    ExactMatrix matrix;
    glm::dvec3 center;
    double radius;
};
std::optional<RandomEllipsoid> randomEllipsoid(int trial, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> unit(-1, 1);
    const double magnitude = std::pow(10.0, static_cast<int>(trial % 9) - 4);
    ExactMatrix m = ExactMatrix::identity();
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 4; ++j) m.at(i, j) = exact::Rational(unit(rng) * magnitude);
    if (!m.inverse()) return std::nullopt;
    const glm::dvec3 c(unit(rng) * 100, unit(rng), unit(rng) * 1e-3);
    const double r = std::fabs(unit(rng)) * magnitude + 1e-9;
    return RandomEllipsoid{m, c, r};
}

// Coordinate i of the world point w (c + r u), in long double from the rounded matrix w.
long double worldCoordinate(const glm::dmat4& w, const glm::dvec3& c, double r, const long double (&u)[3], int i) {
    long double p = w[3][i];
    for (int j = 0; j < 3; ++j) p += static_cast<long double>(w[j][i]) * (c[j] + r * u[j]);
    return p;
}

// Points of the transformed sphere, M (c + r u) for unit u, worked out in long double from the
// rounded matrix, lie in its world box, for shears, rotations and scales of every size.
TEST(TransformedPrimitive, TheWorldBoxHoldsTheEllipsoid) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> unit(-1, 1);
    for (int trial = 0; trial < 200; ++trial) {
        const std::optional<RandomEllipsoid> e = randomEllipsoid(trial, rng);
        if (!e) continue;
        const TransformFrame frame(e->matrix);
        const glm::dvec3& c = e->center;
        const double r = e->radius;
        const BoundingBox box = frame.worldBoxOfSphere(c, r);
        const glm::dmat4& w = frame.toWorld();
        for (int k = 0; k < 200; ++k) {
            long double u[3] = {unit(rng), unit(rng), unit(rng)};
            const long double len = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
            if (k < 6) {  // the extreme points along each axis
                const int row = k / 2;
                const long double rowLength = std::sqrt(static_cast<long double>(w[0][row]) * w[0][row] +
                                                        static_cast<long double>(w[1][row]) * w[1][row] +
                                                        static_cast<long double>(w[2][row]) * w[2][row]);
                for (int j = 0; j < 3; ++j) u[j] = (k % 2 ? -1 : 1) * w[j][row] / rowLength;
            } else {
                for (long double& x : u) x /= len;
            }
            for (int i = 0; i < 3; ++i) {
                const long double p = worldCoordinate(w, c, r, u, i);
                ASSERT_GE(p, box.min[i]) << trial << " " << k << " " << i;
                ASSERT_LE(p, box.max[i]) << trial << " " << k << " " << i;
            }
        }
    }
}

TEST(TransformedPrimitive, TheEnclosingBallHoldsTheEllipsoid) {
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> unit(-1, 1);
    for (int trial = 0; trial < 200; ++trial) {
        const std::optional<RandomEllipsoid> e = randomEllipsoid(trial, rng);
        if (!e) continue;
        const TransformFrame frame(e->matrix);
        const glm::dvec3& c = e->center;
        const double r = e->radius;
        glm::dvec3 ballCenter;
        double ballRadius = 0;
        ASSERT_TRUE(frame.enclosingBallOfSphere(c, r, ballCenter, ballRadius));
        const glm::dmat4& w = frame.toWorld();
        // The farthest points: along the right singular vectors, found by power iteration on
        // M^T M, and random ones.
        long double v[3] = {1, 0.5, 0.25};
        for (int k = 0; k < 300; ++k) {
            long double u[3];
            if (k < 100) {
                long double mv[3], next[3];
                for (int i = 0; i < 3; ++i) {
                    mv[i] = 0;
                    for (int j = 0; j < 3; ++j) mv[i] += static_cast<long double>(w[j][i]) * v[j];
                }
                for (int j = 0; j < 3; ++j) {
                    next[j] = 0;
                    for (int i = 0; i < 3; ++i) next[j] += static_cast<long double>(w[j][i]) * mv[i];
                }
                const long double vLength = std::sqrt(next[0] * next[0] + next[1] * next[1] + next[2] * next[2]);
                for (int j = 0; j < 3; ++j) v[j] = next[j] / vLength;
                for (int j = 0; j < 3; ++j) u[j] = (k % 2 ? -1 : 1) * v[j];
            } else {
                for (long double& x : u) x = unit(rng);
            }
            const long double len = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
            for (long double& x : u) x /= len;
            long double d2 = 0;
            for (int i = 0; i < 3; ++i) {
                const long double p = worldCoordinate(w, c, r, u, i);
                d2 += (p - ballCenter[i]) * (p - ballCenter[i]);
            }
            ASSERT_LE(std::sqrt(d2), static_cast<long double>(ballRadius)) << trial << " " << k;
        }
    }
    // A rotation and a uniform scale: the ball is the transformed sphere itself, nearly.
    ExactMatrix m = ExactMatrix::identity();
    const double s = 2.5, a = 0.6, b = 0.8;  // cos, sin of a rotation about z
    m.at(0, 0) = exact::Rational(s * a), m.at(0, 1) = exact::Rational(-s * b);
    m.at(1, 0) = exact::Rational(s * b), m.at(1, 1) = exact::Rational(s * a);
    m.at(2, 2) = exact::Rational(s), m.at(0, 3) = exact::Rational(3);
    glm::dvec3 ballCenter;
    double ballRadius = 0;
    ASSERT_TRUE(TransformFrame(m).enclosingBallOfSphere(glm::dvec3(1, 2, 3), 0.5, ballCenter, ballRadius));
    EXPECT_GE(ballRadius, 1.25);
    EXPECT_LT(ballRadius, 1.25 * (1 + 1e-9));
}

TEST(TransformedPrimitive, PacketsOfRaysFindTheSameHitsAsOneRayAtATime) {
    // Spheres below sheared, scaled, rotated transforms, crowded: the packet walk's filter
    // passes rays beside the balls around their ellipsoids; every ray must find what the
    // one-ray walk (no filter) finds.
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> unit(-1, 1);
    std::string text = "PerspectiveCamera { center 6 4 9 direction -6 -4 -9 up 0 1 0 angle 22 }\n"
                       "Materials { numMaterials 1 Material { diffuseColor 1 0 0 } }\n"
                       "Group { numObjects 4 MaterialIndex 0\n";
    for (int g = 0; g < 4; ++g) {
        text += "Transform { Translate " + std::to_string(unit(rng)) + " 0 0 Scale 1.4 0.9 " +
                std::to_string(1 + 0.5 * unit(rng)) + " Rotate { 1 0.2 0.3 " + std::to_string(90 * unit(rng)) +
                " } Matrix { 1 0.3 0 0 0 1 0 0 0.2 0 1 0 0 0 0 1 } Group { numObjects 150\n";
        for (int k = 0; k < 150; ++k)
            text += "Sphere { center " + std::to_string(unit(rng)) + " " + std::to_string(unit(rng)) + " " +
                    std::to_string(unit(rng)) + " radius " + std::to_string(0.05 + 0.15 * std::fabs(unit(rng))) + " }\n";
        text += "} }\n";
    }
    text += "}\n";
    Scene scene = parseScene(text, "scene.txt");
    const int size = 48;
    const float tmin = scene.camera->getTMin();
    int hits = 0;
    for (int y0 = 0; y0 < size; y0 += 8)
        for (int x0 = 0; x0 < size; x0 += 8) {
            std::vector<Ray> rays;
            for (int j = y0; j < y0 + 8; ++j)
                for (int i = x0; i < x0 + 8; ++i) rays.push_back(scene.camera->generateRay(pixelSample(i, j, size, size)));
            const Ray* tile[64];
            Hit packet[64];
            bool changed[64];
            for (int k = 0; k < 64; ++k) tile[k] = &rays[static_cast<size_t>(k)];
            scene.root->intersectPacket(tile, packet, changed, 64, tmin);
            for (int k = 0; k < 64; ++k) {
                Hit single;
                const bool any = scene.root->intersect(rays[static_cast<size_t>(k)], single, tmin);
                ASSERT_EQ(changed[k], any) << x0 << "," << y0 << " " << k;
                ASSERT_EQ(packet[k].getObject(), single.getObject()) << x0 << "," << y0 << " " << k;
                ASSERT_EQ(packet[k].getT(), single.getT());
                hits += any;
            }
        }
    EXPECT_GT(hits, size * size / 8);
    EXPECT_LT(hits, size * size);
}

constexpr const char* kTwoMaterials =
    "Background { color 0 0 1 }\n"
    "Materials { numMaterials 2 Material { diffuseColor 1 0 0 } Material { diffuseColor 0 1 0 } }\n";

int countRed(const Image& image) {
    int n = 0;
    for (int j = 0; j < image.height(); ++j)
        for (int i = 0; i < image.width(); ++i) {
            const uint8_t* p = image.row(j) + 3 * i;
            EXPECT_TRUE((p[0] == 255 && p[1] == 0) || (p[0] == 0 && p[1] == 255) || p[2] == 255);
            n += p[0] == 255;
        }
    return n;
}

int countGreen(const Image& image) {
    int n = 0;
    for (int j = 0; j < image.height(); ++j)
        for (int i = 0; i < image.width(); ++i) n += image.row(j)[3 * i + 1] == 255;
    return n;
}

// One sphere written twice, through nested transforms and through one: the same t at every
// pixel, so the one earlier in depth-first order is seen, whichever way it is nested and
// with a group between the transforms.
TEST(TransformedPrimitive, TiesGoToTheEarlierInDepthFirstOrder) {
    const std::string nested =
        "Transform { Translate 0.1 0 0 Group { numObjects 1 Transform { Translate 0 0.2 0.3 UniformScale 0.7 "
        "Sphere { center 0 0 0 radius 1 } } } }";
    const std::string single = "Transform { Translate 0.1 0.2 0.3 Scale 0.7 0.7 0.7 Sphere { center 0 0 0 radius 1 } }";
    for (const char* camera : {"OrthographicCamera { center 0.1 0.2 10 direction 0 0 -1 up 0 1 0 size 1.5 }\n",
                               "PerspectiveCamera { center 0 0 5 direction 0.1 0.2 -4.7 up 0 1 0 angle 25 }\n"}) {
        for (const bool nestedFirst : {true, false}) {
            const std::string text = std::string(camera) + kTwoMaterials + "Group { numObjects 2 MaterialIndex 0 " +
                                     (nestedFirst ? nested : single) + " MaterialIndex 1 " +
                                     (nestedFirst ? single : nested) + " }\n";
            Scene scene = parseScene(text, "scene.txt");
            RenderSettings settings;
            settings.width = settings.height = 16;
            const RenderedImages images = render(scene, settings);
            EXPECT_EQ(countGreen(images.color), 0) << camera << nestedFirst;
            EXPECT_GT(countRed(images.color), 50) << camera << nestedFirst;
        }
    }
}

}  // namespace
}  // namespace rt
