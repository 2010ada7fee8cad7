#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "raytracer/material.h"
#include "raytracer/plain_sphere_block.h"
#include "raytracer/sphere.h"
#include "raytracer/sphere_store.h"

namespace rt {

// A run of a group's items that are plain Sphere blocks (plain_sphere_block.h) and
// "MaterialIndex n" lines, as a large scene is written, read without the tokenizer from one
// offset until another, or until the first item that is anything else (another object, the
// group's '}', a material index out of range, a sphere before any material, a block not written
// plainly, an error): that one, and all after it, are the grammar rules' to read. A long run is
// split into parts read on threads of their own (readSphereRunInParts), each part starting at a
// "Sphere" keyword found after its share of the text: the parse stays that of the rules as long
// as each part ends exactly where the next begins, which the caller checks part by part. Each
// part builds its spheres where they stay (in a store the scene then keeps), so that nothing of
// a million spheres is built twice or built on one thread.
struct SphereRun {
    SphereStore spheres;                 // in file order
    const Material* startMaterial = nullptr;  // in effect where it starts (null: none yet)
    const Material* material = nullptr;  // in effect where it stops
    size_t stop = 0;                     // the offset of the token it stopped at (or the text's end)
    bool reachedUntil = false;           // it stopped at `until`, having read everything before
};

// The scene's materials, and the one in effect where a run starts (null: none yet).
struct RunMaterials {
    const std::vector<std::unique_ptr<Material>>& defined;
    const Material* current;
};

// The run at offset from (a token's start), until offset until (npos: no limit), of at most
// maxSpheres spheres (the one after them stops it).
SphereRun readSphereRun(std::string_view text, size_t from, size_t until, RunMaterials materials,
                        size_t maxSpheres = SIZE_MAX);

// The run at from in parts: where each part starts (from first), and each part's run. A part
// after the first starts with the material of the last "MaterialIndex" before it in the run,
// which is the one in effect there if the parts before it read up to it.
struct SphereRunParts {
    std::vector<size_t> starts;
    std::vector<SphereRun> runs;
};
SphereRunParts readSphereRunInParts(std::string_view text, size_t from, RunMaterials materials);

}  // namespace rt
