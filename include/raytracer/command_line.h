#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "raytracer/intersection_method.h"
#include "raytracer/scene_number.h"

namespace rt {

struct DepthOutput {
    SceneNumber dmin;
    SceneNumber dmax;
    std::string path;
};

// -diff: the rendered colour image against a reference image, and where to draw how they differ.
struct DiffOutput {
    std::string reference;
    std::string path;
};

struct Options {
    bool help = false;
    bool version = false;
    std::string input;
    int width = 0;
    int height = 0;
    std::optional<std::string> output;
    std::optional<DepthOutput> depth;
    std::optional<std::string> rayParameter;  // -t: the hit's t as 32-bit floats
    std::optional<DiffOutput> diff;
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

// An image the run writes, with the flag that names it.
struct NamedOutput {
    std::string_view flag;
    std::string path;
};

// Every image the options ask for, in the order they are written.
std::vector<NamedOutput> outputsOf(const Options& options);

// Parses the arguments after the program name. Throws UsageError.
Options parseCommandLine(const std::vector<std::string>& args);

// The text -help prints: the synopsis, then every flag with its description in one column.
std::string usageText();

}  // namespace rt
