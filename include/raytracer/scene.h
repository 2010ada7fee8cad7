#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "raytracer/camera.h"
#include "raytracer/fog.h"
#include "raytracer/group.h"
#include "raytracer/light.h"
#include "raytracer/material.h"
#include "raytracer/mesh_triangles.h"
#include "raytracer/sphere.h"
#include "raytracer/sphere_store.h"
#include "raytracer/triangle.h"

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
    std::optional<Fog> fog;
    std::vector<std::unique_ptr<Material>> materials;
    std::vector<DirectionalLight> lights;
    std::deque<Sphere> spheres;
    // The spheres of long runs (sphere_run.h), one store for each part of a run read on a thread
    // of its own, where they were built.
    std::deque<SphereStore> sphereRuns;
    std::deque<Triangle> triangles;  // the scene file's own; a mesh's are in meshes
    std::deque<MeshTriangles> meshes;  // the triangles of each .obj mesh, and its vertices
    std::deque<Group> groups;
    std::vector<std::unique_ptr<Object3D>> otherObjects;  // planes, transforms
    Group* root = nullptr;
    // Whether any object may show a back face: all but spheres. Whether the camera can see a
    // sphere's back (a perspective one inside it) is backFacesPossible's (back_faces.h).
    bool backFacesPossible = false;

    size_t sphereCount() const {
        size_t n = spheres.size();
        for (const auto& run : sphereRuns) n += run.size();
        return n;
    }
};

}  // namespace rt
