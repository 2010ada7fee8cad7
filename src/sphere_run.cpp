#include "raytracer/sphere_run.h"

#include <cstring>

#include "raytracer/parallel_parts.h"
#include "raytracer/plain_run.h"

namespace rt {

namespace {

using plain_run::isSpace;
using plain_run::wordAt;

constexpr char kMaterialIndex[] = "MaterialIndex";
constexpr size_t kMaterialIndexSize = sizeof kMaterialIndex - 1;

// The material of the line "MaterialIndex n" at `at` (plain_run::materialIndexEnd), and where
// its token ends; null if it is not one.
const Material* materialIndexAt(std::string_view text, size_t at, const RunMaterials& materials, size_t& end) {
    int32_t index = -1;
    const size_t indexEnd = plain_run::materialIndexEnd(text, at, materials.defined.size(), index);
    if (indexEnd == std::string_view::npos) return nullptr;
    end = indexEnd;
    return materials.defined[static_cast<size_t>(index)].get();
}

// The material in effect at `start` of a run from `from`, if the run reads up to start: that of
// the last "MaterialIndex" between them, or the run's first. Found backwards by its last
// letter, 'x', which no other token of a run has ("Sphere", "center", "radius", numbers,
// braces): memrchr skips a million spheres' megabytes after a single MaterialIndex quickly.
const Material* materialBefore(std::string_view text, size_t from, size_t start, const RunMaterials& materials) {
    size_t end = start;
    while (end > from) {
        const void* x = ::memrchr(text.data() + from, 'x', end - from);
        if (!x) break;
        const size_t last = static_cast<size_t>(static_cast<const char*>(x) - text.data());
        if (last + 1 >= from + kMaterialIndexSize) {
            const size_t at = last + 1 - kMaterialIndexSize;
            if (text.compare(at, kMaterialIndexSize, kMaterialIndex) == 0) {
                size_t indexEnd = 0;
                return materialIndexAt(text, at, materials, indexEnd);  // null if not one: the run stops before
            }
        }
        end = last;
    }
    return materials.current;
}

// Reads the run into run, its material in effect at from already set.
void readInto(SphereRun& run, std::string_view text, size_t from, size_t until, const RunMaterials& materials,
              size_t maxSpheres) {
    size_t at = from;
    run.material = run.startMaterial;
    PlainSphere sphere;
    for (;;) {
        while (at < text.size() && isSpace(text[at])) ++at;  // a line's end and indentation
        if (at == until) {
            run.reachedUntil = true;
            break;
        }
        if (wordAt(text, at, "Sphere")) {
            // A sphere before any material, or one too many, is the rules' to report.
            if (!run.material || run.spheres.size() == maxSpheres || !readPlainSphere(text, at, sphere)) break;
            run.spheres.emplace_back(sphere.center, sphere.radius, run.material, Sphere::ShortestDecimals{});
            at = sphere.end;
        } else if (wordAt(text, at, kMaterialIndex)) {
            size_t end = 0;
            const Material* material = materialIndexAt(text, at, materials, end);
            if (!material) break;
            run.material = material;
            at = end;
        } else {
            break;
        }
    }
    run.stop = at;
}

}  // namespace

SphereRun readSphereRun(std::string_view text, size_t from, size_t until, RunMaterials materials, size_t maxSpheres) {
    SphereRun run;
    run.startMaterial = materials.current;
    readInto(run, text, from, until, materials, maxSpheres);
    return run;
}

SphereRunParts readSphereRunInParts(std::string_view text, size_t from, RunMaterials materials) {
    SphereRunParts result;
    result.starts = plain_run::partStarts(text, from, {"Sphere"});  // guesses the caller checks
    const size_t count = result.starts.size();
    result.runs = std::vector<SphereRun>(count);  // built in place: a deque of spheres does not move
    runParts(static_cast<int>(count), [&](int part) {
        const size_t p = static_cast<size_t>(part);
        SphereRun& run = result.runs[p];
        run.startMaterial = p == 0 ? materials.current : materialBefore(text, from, result.starts[p], materials);
        readInto(run, text, result.starts[p], p + 1 < count ? result.starts[p + 1] : std::string_view::npos, materials,
                 SIZE_MAX);
    });
    return result;
}

}  // namespace rt
