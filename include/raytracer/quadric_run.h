#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "raytracer/capped_quadric.h"

namespace rt {

// A Cylinder or Cone block as large scene files write it, read in one pass over its bytes:
// "Cylinder" '{' "base" x y z "top" x y z "radius" r '}' (a Cone's "apex" for "top"),
// separated by spaces, each number plain decimal as a plain Sphere block's
// (plain_block_cursor.h), r > 0 and base != end. Such a block gives the solid the grammar's
// rule gives, every number the shortest decimal of its double.
struct PlainQuadricBlock {
    WrittenQuadric numbers;
    bool cone = false;
    size_t end = 0;  // the offset just past the closing brace
};
// The block whose keyword starts at offset, if written plainly; otherwise nothing, and the
// parser reads it by the rules (which also say what is wrong with it).
std::optional<PlainQuadricBlock> readPlainQuadricBlock(std::string_view text, size_t offset);

// A run of a group's items that are plain Cylinder and Cone blocks and "MaterialIndex n" lines,
// read as a run of spheres is (sphere_run.h, plain_run.h): in parts, each starting at a
// "Cylinder" or "Cone" keyword, which the caller checks meet.
struct QuadricRun {
    struct Item {
        // Made by the part's thread, its material not yet set (setMaterial): a part's index -1
        // is the material in effect where the part before it ends.
        std::unique_ptr<CappedQuadric> solid;
        int32_t material;  // the material index in effect: -1 before the run's first MaterialIndex
        size_t offset;     // of its keyword
    };
    std::vector<Item> solids;
    int32_t material = -1;  // in effect where the run stops
    size_t stop = 0;        // the offset of the token it stopped at (or the text's end)
    bool reachedUntil = false;
};

struct QuadricRunParts {
    std::vector<size_t> starts;
    std::vector<QuadricRun> runs;
};
// The run at from (a token's start), with materialCount materials defined, in parts.
QuadricRunParts readQuadricRunInParts(std::string_view text, size_t from, size_t materialCount);

}  // namespace rt
