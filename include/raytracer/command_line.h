#pragma once

#include <optional>
#include <string>
#include <vector>

#include "raytracer/intersection_method.h"
#include "raytracer/scene_number.h"

namespace rt {

struct DepthOutput {
    SceneNumber dmin;
    SceneNumber dmax;
    std::string path;
};

struct Options {
    bool help = false;
    std::string input;
    int width = 0;
    int height = 0;
    std::optional<std::string> output;
    std::optional<DepthOutput> depth;
    std::optional<std::string> normals;
    bool shadeBack = false;
    bool specularFix = false;
    // -gui, -tessellation, -gouraud: they drive the course's OpenGL preview, which this
    // program does not have; accepted so the course's command lines run as printed.
    bool previewFlags = false;
    int threads = 0;  // 0: one per core
    IntersectionMethod method = IntersectionMethod::Exact;
    bool stats = false;
};

// Parses the arguments after the program name. Throws UsageError.
Options parseCommandLine(const std::vector<std::string>& args);

// The text -help prints.
std::string usageText();

}  // namespace rt
