#pragma once

#include <string>
#include <string_view>

#include "raytracer/scene.h"

namespace rt {

// Groups may nest this deep; deeper is an error, not a stack overflow.
inline constexpr int kMaxGroupNesting = 1000;

// Parses a scene (grammar in README.md) by recursive descent, one function per rule. Throws
// ParseError naming fileName, line and column of the first problem.
Scene parseScene(std::string_view text, const std::string& fileName);

// Reads and parses a file; throws InputError if it cannot be read.
Scene loadScene(const std::string& path);

}  // namespace rt
