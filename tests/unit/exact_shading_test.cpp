// Exact shading: scenes built so that a colour byte, a normal byte or a back-face test lies
// exactly on its boundary, where the doubles of the shading formula land on the wrong side
// (every test but SphereNormalAndColourOnABoundary was checked to fail with the double-precision
// shading this replaced).
#include <gtest/gtest.h>

#include <array>
#include <limits>
#include <string>

#include "raytracer/fog.h"
#include "raytracer/renderer.h"
#include "raytracer/scene_parser.h"
#include "raytracer/shading.h"

namespace rt {
namespace {

// An orthographic view down -z over [-1, 1]^2, one white light shining along -z (so L = +z
// and, with V = +z, the half vector H = +z too), no ambient light.
const std::string kHeadOnLight = "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 2 }\n"
                                 "Lights { numLights 1 DirectionalLight { direction 0 0 -1 color 1 1 1 } }\n"
                                 "Background { color 0 0 0 ambientLight 0 0 0 }\n";

struct Pixel {
    std::array<int, 3> color;
    std::array<int, 3> normal;
};

// Pixel (i, j) (j from the bottom) of a w x h render, colour and normals image.
Pixel render(const std::string& text, int w = 2, int h = 2, int i = 0, int j = 0, bool shadeBack = false) {
    Scene scene = parseScene(text, "scene.txt");
    RenderSettings settings;
    settings.width = w;
    settings.height = h;
    settings.normals = true;
    settings.shadeBack = shadeBack;
    const RenderedImages images = rt::render(scene, settings);
    const uint8_t* c = images.color.row(h - 1 - j) + 3 * i;
    const uint8_t* n = images.normals.row(h - 1 - j) + 3 * i;
    return Pixel{{c[0], c[1], c[2]}, {n[0], n[1], n[2]}};
}

TEST(ExactShading, DiffuseByteOnABoundary) {
    // N = (0, 3, 4) / 5, so N.L = 4/5 exactly and c = kd 4/5 = (0.8, 0.4, 0.72): 255 c =
    // (204, 102, 183.6). The rounded unit normal's 0.8 lies below 4/5: doubles gave 203, 101.
    const Pixel p = render(kHeadOnLight + "Materials { numMaterials 1 Material { diffuseColor 1 0.5 0.9 } }\n"
                                          "Group { numObjects 1 MaterialIndex 0 Plane { normal 0 3 4 offset 0 } }\n");
    EXPECT_EQ(p.color, (std::array<int, 3>{204, 102, 183}));
}

TEST(ExactShading, NormalByteOnABoundary) {
    // |n| = (0, 3/5, 4/5): 255 |n| = (0, 153, 204) exactly (doubles gave 203 for 4/5).
    const std::string objects = "Materials { numMaterials 1 Material { diffuseColor 1 1 1 } }\n"
                                "Group { numObjects 1 MaterialIndex 0 Plane { normal 0 3 4 offset 0 } }\n";
    EXPECT_EQ(render(kHeadOnLight + objects).normal, (std::array<int, 3>{0, 153, 204}));
    // A triangle's normal (b - a) x (c - a) = (0, -12, 16): the same bytes.
    const std::string triangle = "Materials { numMaterials 1 Material { diffuseColor 1 1 1 } }\n"
                                 "Group { numObjects 1 MaterialIndex 0 Triangle { vertex0 -4 -3 0 vertex1 4 -3 0 "
                                 "vertex2 0 3 4.5 } }\n";
    EXPECT_EQ(render(kHeadOnLight + triangle, 2, 2, 1, 1).normal, (std::array<int, 3>{0, 153, 204}));
}

TEST(ExactShading, SphereNormalAndColourOnABoundary) {
    // Pixel 3 of a 4x1 view of size 8 samples x = 3, 4 from the centre (-1, 0, 0) of a sphere
    // of radius 5: it meets it at (4, 0, 3) from the centre, n = (4/5, 0, 3/5), and a light
    // shining along -x gives N.L = 4/5 exactly. (Doubles happen to get these right: p - c is
    // computed exactly here. The test holds the sphere's exact normal to the same answer.)
    const std::string text = "OrthographicCamera { center 0 0 100 direction 0 0 -1 up 0 1 0 size 8 }\n"
                             "Lights { numLights 1 DirectionalLight { direction -1 0 0 color 1 1 1 } }\n"
                             "Background { color 0 0 0 ambientLight 0 0 0 }\n"
                             "Materials { numMaterials 1 Material { diffuseColor 1 0.5 0.9 } }\n"
                             "Group { numObjects 1 MaterialIndex 0 Sphere { center -1 0 0 radius 5 } }\n";
    const Pixel p = render(text, 4, 1, 3, 0);
    EXPECT_EQ(p.normal, (std::array<int, 3>{204, 0, 153}));
    EXPECT_EQ(p.color, (std::array<int, 3>{204, 102, 183}));
}

TEST(ExactShading, BackFaceAtADotOfTenToTheMinusThirteen) {
    // A plane almost along the view: d.n = +1e-13 / |n| is a back face (black without
    // -shade_back), -1e-13 / |n| a front face. Doubles called both edge-on (front).
    const std::string camera = "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 2 }\n"
                               "Materials { numMaterials 1 Material { diffuseColor 1 1 1 } }\n";
    const Pixel back = render(camera + "Group { numObjects 1 MaterialIndex 0 Plane { normal 1 0 -1e-13 offset 0 } }\n");
    EXPECT_EQ(back.color, (std::array<int, 3>{0, 0, 0}));
    EXPECT_EQ(back.normal, (std::array<int, 3>{254, 0, 0}));  // shown as it is: 255 (1 - 5e-27)
    const Pixel front = render(camera + "Group { numObjects 1 MaterialIndex 0 Plane { normal 1 0 1e-13 offset 0 } }\n");
    EXPECT_EQ(front.color, (std::array<int, 3>{255, 255, 255}));
    const Pixel shaded =
        render(camera + "Group { numObjects 1 MaterialIndex 0 Plane { normal 1 0 -1e-13 offset 0 } }\n", 2, 2, 0, 0, true);
    EXPECT_EQ(shaded.color, (std::array<int, 3>{255, 255, 255}));
}

TEST(ExactShading, PhongHighlightWithAnIntegerExponentOnABoundary) {
    // N = (0, 3, 4) / 5 and H = +z: N.H = 4/5, spec = (4/5)^2 = 0.64; c = 0.5 * 0.8 + 0.625 *
    // 0.64 = 0.8, 255 c = 204 exactly (doubles gave 203).
    const Pixel p = render(kHeadOnLight +
                           "Materials { numMaterials 1 PhongMaterial { diffuseColor 0.5 0.5 0.5 "
                           "specularColor 0.625 0.625 0.625 exponent 2 } }\n"
                           "Group { numObjects 1 MaterialIndex 0 Plane { normal 0 3 4 offset 0 } }\n");
    EXPECT_EQ(p.color, (std::array<int, 3>{204, 204, 204}));
}

TEST(ExactShading, NonIntegerExponentAtTheHighlightsCentre) {
    // N = H = +z: N.H = 1, and 1^0.3 = 1 whatever the exponent; c = kd + ks = (0.2, 0.4, 0.8):
    // 255 c = (51, 102, 204) exactly, where 0.02 + 0.18 in doubles is below 0.2 (they gave 50,
    // 101, 203). The Ziv loop cannot separate it from the boundary; a power of exactly 1 is
    // then decided exactly.
    const Pixel p = render(kHeadOnLight +
                           "Materials { numMaterials 1 PhongMaterial { diffuseColor 0.02 0.04 0.08 "
                           "specularColor 0.18 0.36 0.72 exponent 0.3 } }\n"
                           "Group { numObjects 1 MaterialIndex 0 Plane { normal 0 0 1 offset 0 } }\n");
    EXPECT_EQ(p.color, (std::array<int, 3>{51, 102, 204}));
}

TEST(ExactShading, NonIntegerExponentDecidedByRisingPrecision) {
    // N.H = 4/5 and exponent 1.5: spec = (4/5)^1.5 = 0.7155417527999327..., c = 0.5 * 0.8 +
    // ks spec. With ks = 0.3 the value 255 c = 156.73... is far from a boundary, and the
    // bytes are those of the formula.
    const Pixel p = render(kHeadOnLight +
                           "Materials { numMaterials 1 PhongMaterial { diffuseColor 0.5 0.5 0.5 "
                           "specularColor 0.3 0 1 exponent 1.5 } }\n"
                           "Group { numObjects 1 MaterialIndex 0 Plane { normal 0 3 4 offset 0 } }\n");
    EXPECT_EQ(p.color, (std::array<int, 3>{156, 102, 255}));
}

TEST(ExactShading, FogUnderAPerspectiveCamera) {
    // A 3x1 perspective view of angle 90 from z = 10 at the plane z = 0: pixel 0's ray has
    // direction (-2/3, 0, -1) / sqrt(13/9), so t = 10 sqrt(13) / 3 and z = t cos = 10 exactly;
    // near 8 and far 12 give f = 1/2, and (0.7 + 0.1) / 2 = 0.4: 255 c = 102 exactly.
    const std::string text = "PerspectiveCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 angle 90 }\n"
                             "Background { color 0 0 0 }\n"
                             "Fog { color 0.1 0.1 0.1 near 8 far 12 }\n"
                             "Materials { numMaterials 1 Material { diffuseColor 0.7 0.7 0.7 } }\n"
                             "Group { numObjects 1 MaterialIndex 0 Plane { normal 0 0 1 offset 0 } }\n";
    EXPECT_EQ(render(text, 3, 1, 0, 0).color, (std::array<int, 3>{102, 102, 102}));
    // The same under a light along -z: N.L = 1, c = 0.7 before the fog.
    const std::string lit = "PerspectiveCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 angle 90 }\n"
                            "Lights { numLights 1 DirectionalLight { direction 0 0 -1 color 1 1 1 } }\n"
                            "Background { color 0 0 0 ambientLight 0 0 0 }\n"
                            "Fog { color 0.1 0.1 0.1 near 8 far 12 }\n"
                            "Materials { numMaterials 1 Material { diffuseColor 0.7 0.7 0.7 } }\n"
                            "Group { numObjects 1 MaterialIndex 0 Plane { normal 0 0 1 offset 0 } }\n";
    EXPECT_EQ(render(lit, 3, 1, 0, 0).color, (std::array<int, 3>{102, 102, 102}));
}

// tests/reference/scenes2/cyl_rim_ties_ortho.txt: a cylinder and two cones, lit along the
// view and along -x, the cones' apexes on the pixel centres (1, 16) and (29, 5) of 33x33.
const std::string kRimTies = "OrthographicCamera { center 0 4 4 direction 0 -3 -4 up 0 1 0 size 3.96 }\n"
                             "Lights { numLights 2 DirectionalLight { direction 0 -3 -4 color 0.5 0.5 0.5 }\n"
                             "DirectionalLight { direction -1 0 0 color 0.25 0.5 0.75 } }\n"
                             "Background { color 0.25 0.125 0 ambientLight 0.125 0.125 0.125 }\n"
                             "Materials { numMaterials 2\n"
                             "PhongMaterial { diffuseColor 0.75 0.75 0.75 specularColor 0.5 0.5 0.5 exponent 2 }\n"
                             "PhongMaterial { diffuseColor 0.5 0.25 0.75 specularColor 0.25 0.25 0.25 exponent 5 } }\n"
                             "Group { numObjects 3 MaterialIndex 0 Cylinder { base 0 -1 0 top 0 1 0 radius 1 }\n"
                             "MaterialIndex 1 Cone { base -1.8 -1 0 apex -1.8 1 0 radius 0.5 }\n"
                             "Cone { base 1.56 1 0 apex 1.56 -0.2 0.6 radius 0.375 } }\n";

TEST(ExactShading, ConeSideInTheLightsPlaneHasNoHighlight) {
    // Column 1 lies in the plane of the first cone's axis and the view: there N_x = 0 exactly,
    // so N.L = 0 for the light along -x, which adds neither diffuse light nor a highlight. The
    // double gradient's N_x was a rounding residue > 0 and added both (97, 62, 138).
    EXPECT_EQ(render(kRimTies, 33, 33, 1, 15).color, (std::array<int, 3>{95, 58, 133}));
}

TEST(ExactShading, ConeApexNormalIsTheAxis) {
    // At the first cone's apex the side's gradient vanishes: the normal is the axis (0, 1, 0),
    // not the direction of the doubles' rounding noise (normals (114, 0, 228)).
    const Pixel apex = render(kRimTies, 33, 33, 1, 16);
    EXPECT_EQ(apex.normal, (std::array<int, 3>{0, 255, 0}));
    EXPECT_EQ(apex.color, (std::array<int, 3>{56, 29, 83}));
    // The second cone's axis (0, -1.2, 0.6) faces away from the ray (0, -3, -4): a back face,
    // black, where the noise made a front face (108, 68, 147).
    const Pixel back = render(kRimTies, 33, 33, 29, 5);
    EXPECT_EQ(back.normal, (std::array<int, 3>{0, 228, 114}));
    EXPECT_EQ(back.color, (std::array<int, 3>{0, 0, 0}));
}

TEST(ExactShading, CylinderNormalByteOnABoundary) {
    // On the columns x = +-0.6 of the cylinder of radius 1 the normal is (0.6, 0, 0.8)
    // exactly (seen from (0, 4, 4) along (0, -3, -4), the side point is (0.6, y, 0.8)):
    // 255 |N| = (153, 0, 204). The doubles gave 203 for 0.8.
    EXPECT_EQ(render(kRimTies, 33, 33, 11, 11).normal, (std::array<int, 3>{153, 0, 204}));
}

TEST(ExactShading, FogOfAHitFoundByTheExactFallback) {
    // tests/reference/scenes2/fog_cone_axis_ortho.txt: every ray is perpendicular to the cone's
    // axis, which the filter cannot tell, so each hit is found exactly and its double t carries
    // no bound. The fog factor was then taken as 1/2 (104, 132, 234 here); from the exact
    // depth z = t it is 0.42..., as the reference renderer gives.
    const std::string text = "OrthographicCamera { center 0 2 6 direction 0 0 -1 up 0 1 0 size 2 }\n"
                             "Lights { numLights 1 DirectionalLight { direction -1 0 -1 color 0.5 0.75 1 } }\n"
                             "Background { color 0.25 0.5 0.75 ambientLight 0.25 0.5 0 }\n"
                             "Fog { color 0.5 0.25 1 near 3 far 7 }\n"
                             "Materials { numMaterials 1 PhongMaterial { diffuseColor 0.2 0.6 0.4 "
                             "specularColor 0.75 0.25 1 exponent 2 } }\n"
                             "Group { numObjects 1 MaterialIndex 0 Cone { base 0.25 2 0.5 apex 1.25 2 0.5 radius 1.5 } }\n";
    EXPECT_EQ(render(text, 24, 24, 15, 23).color, (std::array<int, 3>{98, 151, 229}));
}

TEST(ExactShading, NormalAndColourInsideATransform) {
    // The plane's normal (0, 2.1, 0.4) through the inverse transpose of Scale 0.3 0.7 0.1 is
    // (0, 3, 4) in the world: N.L = 4/5 and 255 |N| = (0, 153, 204) exactly, as outside a
    // transform (DiffuseByteOnABoundary). From doubles: (203, 101, 183) and (0, 153, 203).
    const Pixel p = render(kHeadOnLight + "Materials { numMaterials 1 Material { diffuseColor 1 0.5 0.9 } }\n"
                                          "Group { numObjects 1 MaterialIndex 0 Transform { Scale 0.3 0.7 0.1 "
                                          "Plane { normal 0 2.1 0.4 offset 0 } } }\n");
    EXPECT_EQ(p.color, (std::array<int, 3>{204, 102, 183}));
    EXPECT_EQ(p.normal, (std::array<int, 3>{0, 153, 204}));
}

TEST(ExactShading, ConeApexInsideATransform) {
    // The rim-ties scene with its second cone moved by Translate 0 0 0 (through nested
    // transforms): its apex normal is still the axis, and a back face.
    std::string text = kRimTies;
    const std::string cone = "Cone { base 1.56 1 0 apex 1.56 -0.2 0.6 radius 0.375 }";
    text.replace(text.find(cone), cone.size(),
                 "Transform { Translate 0 0 0 Transform { UniformScale 1 " + cone + " } }");
    const Pixel back = render(text, 33, 33, 29, 5);
    EXPECT_EQ(back.normal, (std::array<int, 3>{0, 228, 114}));
    EXPECT_EQ(back.color, (std::array<int, 3>{0, 0, 0}));
    EXPECT_EQ(render(text, 33, 33, 1, 15).color, (std::array<int, 3>{95, 58, 133}));
}

TEST(ExactShading, FogOfAnUnboundedDepthWithoutAnExactRay) {
    // A hit whose t carries no bound, on a ray no exact arithmetic can rebuild: the bytes come
    // from the doubles, with f from t (2 of near 0 .. far 8: f = 1/4, 255 * 3/4 = 191.25), not
    // from the middle of f's unbounded interval (1/2: 127).
    const Material white(glm::vec3(1.0f));
    const Shader shader({}, Color(glm::vec3(0.0f)), false);
    Fog fog;
    fog.color = Color(glm::vec3(0.0f));
    fog.near = SceneNumber(0.0);
    fog.far = SceneNumber(8.0);
    const Ray ray(glm::dvec3(0.0, 0.0, 10.0), glm::dvec3(0.0, 0.0, -1.0));
    Hit hit;
    hit.set(2.0, std::numeric_limits<double>::infinity(), &white, nullptr, glm::dvec3(0.0, 0.0, 8.0));
    LazyExactHit exactHit(ray, hit, 0.0f);
    const glm::dvec3 normal(0.0, 0.0, 1.0);
    EXPECT_EQ(fog.bytes(shader, false, ray, hit, normal, exactHit, glm::dvec3(0.0, 0.0, -1.0)),
              (std::array<uint8_t, 3>{191, 191, 191}));
}

}  // namespace
}  // namespace rt
