#include "raytracer/sphere_run.h"

#include "raytracer/plain_run.h"

namespace rt {

namespace {

// The plain Sphere block at at, added to run: its end, or npos if there is none.
size_t readSphereItem(SphereRun& run, std::string_view text, size_t at) {
    if (!plain_run::wordAt(text, at, "Sphere")) return std::string_view::npos;
    const auto block = readPlainSphereBlock(text, at);
    if (!block) return std::string_view::npos;
    run.spheres.push_back({block->centerValue(), block->radius.value, run.material, at});
    return block->end;
}

}  // namespace

SphereRun readSphereRun(std::string_view text, size_t from, size_t until, size_t materialCount) {
    SphereRun run;
    plain_run::readRun(run, text, from, until, materialCount, [&](size_t at) { return readSphereItem(run, text, at); });
    return run;
}

SphereRunParts readSphereRunInParts(std::string_view text, size_t from, size_t materialCount) {
    SphereRunParts result;
    plain_run::readRunInParts(
        result.starts, result.runs, text, from, materialCount, {"Sphere"},
        // Room for a sphere every 64 bytes (a line of a large scene is about that).
        [](SphereRun& run, size_t bytes) { run.spheres.reserve(bytes / 64 + 16); },
        [&](SphereRun& run, size_t at) { return readSphereItem(run, text, at); });
    return result;
}

}  // namespace rt
