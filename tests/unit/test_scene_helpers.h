#pragma once
// What the geometry tests share: a tmin of minus infinity, exact numbers from text, and the
// materials they colour their spheres with.

#include <gtest/gtest.h>

#include <limits>

#include "raytracer/material.h"
#include "raytracer/scene_number.h"

namespace rt::test {

inline constexpr float kNoTMin = -std::numeric_limits<float>::infinity();

inline SceneNumber number(const char* text) {
    SceneNumber n;
    EXPECT_EQ(parseSceneNumber(text, n), NumberStatus::Ok) << text;
    return n;
}

inline const Material red{glm::vec3(1, 0, 0)};
inline const Material green{glm::vec3(0, 1, 0)};
inline const Material blue{glm::vec3(0, 0, 1)};

}  // namespace rt::test
