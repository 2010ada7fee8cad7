// Fuzz target: scene text -> rt::parseScene -> a 4x4 render of whatever parses.
//
// The contract under test: parsing arbitrary bytes either yields a scene or throws
// rt::ParseError carrying a one-line, printable message that names the file, line and column.
// Any other exception, a crash, a sanitizer report, a hang (-timeout) or runaway memory
// (-rss_limit_mb) is a finding. A scene that parses is rendered (colour and depth, with the
// method chosen by the input's length) so the camera, the grid, the BVH and the exact
// fallback see fuzzed geometry too.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <string_view>

#include "raytracer/diagnostics.h"
#include "raytracer/intersection_method.h"
#include "raytracer/renderer.h"
#include "raytracer/scene_parser.h"

namespace {

constexpr const char* kFileName = "fuzz.txt";

[[noreturn]] void finding(const std::string& what) {
    std::fprintf(stderr, "FINDING (fuzz_scene_parser): %s\n", what.c_str());
    std::abort();
}

// "fuzz.txt:L:C: error: ..." with L, C >= 1, printable ASCII only (describe() escapes the rest).
void checkParseError(const rt::ParseError& e, std::string_view text) {
    const std::string message = e.what();
    const std::string prefix = e.loc().file + ":" + std::to_string(e.loc().line) + ":" +
                               std::to_string(e.loc().column) + ": error: ";
    if (message.compare(0, prefix.size(), prefix) != 0)
        finding("ParseError message does not start with '" + prefix + "': " + message);
    if (e.loc().line < 1 || e.loc().column < 1) finding("ParseError location below 1: " + message);
    for (unsigned char c : message)
        if (c < 0x20 || c >= 0x7f) finding("ParseError message is not one printable line");
    // An error inside a mesh file the scene named (TriangleMesh) names that file instead.
    if (e.loc().file != kFileName) return;
    // The location must lie inside the text or at its very end. LF, CRLF and a lone CR each
    // end a line, as the tokenizer counts them.
    size_t lines = 1;
    for (size_t i = 0; i < text.size(); ++i)
        lines += text[i] == '\n' || (text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n'));
    if (static_cast<size_t>(e.loc().line) > lines) finding("ParseError line past the end: " + message);
    if (e.message().empty()) finding("ParseError with an empty message");
    for (unsigned char c : message)
        if (c < 0x20 || c >= 0x7f) finding("ParseError message is not one printable line");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    std::optional<rt::Scene> scene;
    try {
        scene.emplace(rt::parseScene(text, kFileName));
    } catch (const rt::ParseError& e) {
        checkParseError(e, text);
        return 0;
    } catch (const std::exception& e) {
        finding(std::string("parseScene threw something other than rt::ParseError: ") + e.what());
    } catch (...) {
        finding("parseScene threw a non-std exception");
    }
    if (!scene->camera || !scene->root) finding("parseScene returned a scene without camera or root");

    // The intersection method and the depth range from the input length, so every method
    // (-intersect) and both depth directions get exercised; exact, the default, most often.
    constexpr rt::IntersectionMethod kMethods[] = {
        rt::IntersectionMethod::Exact,          rt::IntersectionMethod::Robust,
        rt::IntersectionMethod::Exact,          rt::IntersectionMethod::DoubleGeometric,
        rt::IntersectionMethod::Exact,          rt::IntersectionMethod::FloatGeometric,
        rt::IntersectionMethod::DoubleAlgebraic, rt::IntersectionMethod::FloatAlgebraic,
    };
    scene->camera->setArithmetic(rt::arithmeticOf(kMethods[size % 8]));
    rt::RenderSettings settings;
    settings.width = 4;
    settings.height = 4;
    settings.color = true;
    const double dmin = -static_cast<double>(size % 17);
    const double dmax = (size % 2 == 0) ? 10.0 : -40.0;
    settings.depth = rt::DepthRange{dmin, dmax};
    settings.threads = 1;
    settings.normals = (size & 1) != 0;  // the normals image and both back-face rules too
    settings.shadeBack = (size & 2) != 0;
    try {
        const rt::RenderedImages images = rt::render(*scene, settings);
        if (images.color.width() != 4 || images.depth.height() != 4) finding("wrong image size");
    } catch (const std::exception& e) {
        finding(std::string("render threw: ") + e.what());
    }
    return 0;
}
