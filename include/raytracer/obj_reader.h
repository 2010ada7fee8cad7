#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "raytracer/triangle_vertices.h"

namespace rt {

// A triangle mesh as an .obj file gives it: vertices, and faces as three 0-based indices.
struct ObjMesh {
    TriangleVertices vertices;
    std::vector<std::array<uint32_t, 3>> faces;
};

// Reads the .obj subset the course's meshes use, line by line (COURSE.md section 9, rule 10):
// "v x y z" and "f i j k" with 1-based indices ("i/j/k" forms use the first number), comment
// lines starting with '#', empty lines. Anything else is a ParseError naming the .obj file,
// line and column, as are indices out of range and numbers that are not numbers. One pass over
// the text, nothing allocated per line.
ObjMesh parseObj(std::string_view text, const std::string& fileName);

// The same mesh, and the same error, as parseObj, from parts of the text parsed in parallel
// (parseObj itself runs only to report an error).
ObjMesh parseObjInParallel(std::string_view text, const std::string& fileName);

// Reads and parses a file (parseObjInParallel); throws InputError if it cannot be read.
ObjMesh loadObj(const std::string& path);

}  // namespace rt
