#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "raytracer/plain_sphere_block.h"

namespace rt {

// A run of a group's items that are plain Sphere blocks (plain_sphere_block.h) and
// "MaterialIndex n" lines, as a large scene is written, read without the tokenizer from one
// offset until another, or until the first item that is anything else (another object, the
// group's '}', a material index out of range, a block not written plainly, an error): that one,
// and all after it, are the grammar rules' to read. A long run is split into parts read on
// threads of their own (readSphereRunInParts), each part starting at a "Sphere" keyword found
// after its share of the text: the parse stays that of the rules as long as each part ends
// exactly where the next begins, which the caller checks part by part.
struct SphereRun {
    struct Item {
        glm::dvec3 center;  // every number a shortest decimal (plain_sphere_block.h)
        double radius;
        int32_t material;  // the material index in effect: -1 before the run's first MaterialIndex
        size_t offset;     // of its "Sphere" keyword
    };
    std::vector<Item> spheres;
    int32_t material = -1;  // in effect where the run stops
    size_t stop = 0;        // the offset of the token it stopped at (or the text's end)
    bool reachedUntil = false;  // it stopped at `until`, having read everything before
};

// The run at offset from (a token's start), until offset until (npos: no limit), with
// materialCount materials defined.
SphereRun readSphereRun(std::string_view text, size_t from, size_t until, size_t materialCount);

// The run at from in parts: where each part starts (from first), and each part's run.
struct SphereRunParts {
    std::vector<size_t> starts;
    std::vector<SphereRun> runs;
};
SphereRunParts readSphereRunInParts(std::string_view text, size_t from, size_t materialCount);

}  // namespace rt
