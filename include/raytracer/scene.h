#pragma once

#include <deque>
#include <memory>
#include <vector>

#include "raytracer/camera.h"
#include "raytracer/group.h"
#include "raytracer/material.h"
#include "raytracer/sphere.h"

namespace rt {

// Everything a scene file describes. The scene owns all of it; groups point into it. Objects
// live in deques, which allocate in blocks and never move an element: a million spheres are
// a few hundred allocations, not a million.
struct Scene {
    std::unique_ptr<Camera> camera;
    // The course parser's defaults: a grey background when the scene gives none, and no
    // ambient light (assignment 2's shading forces it to white when there are no lights).
    Color background{SceneVec3(0.5, 0.5, 0.5)};
    Color ambientLight;
    std::vector<std::unique_ptr<Material>> materials;
    std::deque<Sphere> spheres;
    std::deque<Group> groups;
    Group* root = nullptr;
};

}  // namespace rt
