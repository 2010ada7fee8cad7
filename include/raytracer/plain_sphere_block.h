#pragma once

#include <cstddef>
#include <optional>
#include <string_view>

#include <glm/vec3.hpp>

#include "raytracer/scene_number.h"

namespace rt {

// A Sphere block as scene files write it a million times over, read in one pass over its
// bytes: "Sphere" '{' "center" x y z "radius" r '}', separated by spaces (the tokenizer's),
// each number plain decimal ([+-] digits [. digits]) of at most 15 significant digits and at
// most 22 after the point, and r > 0. Such numbers are exactly what parseSceneNumber makes of
// them (Clinger's fast path, and within the geometry's range), so the block gives the same
// sphere as the grammar's rules. Every number is the shortest decimal of its double
// (isShortestDecimal), and the geometry is within range (isGeometryMagnitude).
struct PlainSphereBlock {
    SceneNumber center[3];
    SceneNumber radius;
    size_t end = 0;  // the offset just past the closing brace

    glm::dvec3 centerValue() const { return {center[0].value, center[1].value, center[2].value}; }
};

// The block whose "Sphere" keyword starts at offset in text, if written plainly; otherwise
// nothing, and the parser reads it by the rules (which also say what is wrong with it).
std::optional<PlainSphereBlock> readPlainSphereBlock(std::string_view text, size_t offset);

// The same block's numbers as doubles only (their exact values are the shortest decimals of
// these doubles, so nothing else needs keeping), read faster: eight digits at a time, without
// looking for the '}' first. Reads exactly the blocks readPlainSphereBlock reads, to the same
// doubles; false for every other.
struct PlainSphere {
    glm::dvec3 center;
    double radius = 0;
    size_t end = 0;  // the offset just past the closing brace
};
bool readPlainSphere(std::string_view text, size_t offset, PlainSphere& out);

}  // namespace rt
