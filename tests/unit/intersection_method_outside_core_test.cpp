// The -intersect methods are a benchmark concern (intersection_method.h): the core (rays and
// their contexts, hits, objects, groups, the primitives, the cameras, the accelerators, the
// renderer) knows only RayArithmetic's fields, and the names live with the command line.
// This file fails to build if a core header brings IntersectionMethod into namespace rt
// again, and its test fails if any file of the library outside the command line names it.
#include "raytracer/bvh.h"
#include "raytracer/camera.h"
#include "raytracer/capped_quadric.h"
#include "raytracer/cone.h"
#include "raytracer/cylinder.h"
#include "raytracer/depth_order.h"
#include "raytracer/group.h"
#include "raytracer/hit.h"
#include "raytracer/image_plane_grid.h"
#include "raytracer/object3d.h"
#include "raytracer/orthographic_camera.h"
#include "raytracer/perspective_camera.h"
#include "raytracer/plane.h"
#include "raytracer/plane_grid.h"
#include "raytracer/ray.h"
#include "raytracer/ray_arithmetic.h"
#include "raytracer/ray_parameter.h"
#include "raytracer/renderer.h"
#include "raytracer/scene.h"
#include "raytracer/scene_parser.h"
#include "raytracer/shading.h"
#include "raytracer/sphere.h"
#include "raytracer/transform.h"
#include "raytracer/triangle.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

// Qualified lookup of rt::IntersectionMethod finds a declaration in rt itself first, and only
// without one the probe's, through the using-directive: so the two are the same type exactly
// when no header above declared rt::IntersectionMethod.
namespace rt {
namespace outside_core_probe {
struct IntersectionMethod {};
}  // namespace outside_core_probe
using namespace outside_core_probe;
}  // namespace rt
static_assert(std::is_same_v<rt::IntersectionMethod, rt::outside_core_probe::IntersectionMethod>,
              "a core header declares rt::IntersectionMethod (include intersection_method.h only "
              "where the command line maps a method's name onto a RayArithmetic)");

namespace rt {
namespace {

std::string contentsOf(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The files allowed to name the methods: the table itself and the command line that reads it.
const std::set<std::string> kAllowed = {
    "include/raytracer/intersection_method.h", "src/intersection_method.cpp",
    "include/raytracer/command_line.h",        "src/command_line.cpp",
    "src/main.cpp",
};

TEST(IntersectionMethodOutsideCore, NoLibraryFileButTheCommandLineNamesIt) {
    const std::filesystem::path root(RAYTRACER_SOURCE_DIR);
    std::vector<std::string> offenders;
    size_t scanned = 0;
    for (const char* dir : {"include/raytracer", "src"}) {
        for (const auto& entry : std::filesystem::recursive_directory_iterator(root / dir)) {
            if (!entry.is_regular_file()) continue;
            const std::string relative = entry.path().lexically_relative(root).generic_string();
            ++scanned;
            if (kAllowed.count(relative)) continue;
            const std::string text = contentsOf(entry.path());
            if (text.find("IntersectionMethod") != std::string::npos ||
                text.find("intersection_method.h") != std::string::npos)
                offenders.push_back(relative);
        }
    }
    EXPECT_GT(scanned, 50u) << "the source tree was not found at " << root;
    EXPECT_TRUE(offenders.empty()) << "name IntersectionMethod outside the command line: "
                                   << ::testing::PrintToString(offenders);
}

}  // namespace
}  // namespace rt
