// TriangleMesh: the triangles of an .obj file (obj_reader.h), in a group of their own.
#include <sys/stat.h>

#include <string>
#include <utility>

#include "raytracer/obj_reader.h"
#include "raytracer/release_memory.h"
#include "raytracer/scene.h"
#include "raytracer/scene_grammar.h"

namespace rt {

namespace {

// The .obj file is looked for beside the scene file first, then in the working directory.
Object3D& parseTriangleMesh(SceneParser& in, int) {
    const Token keyword = in.tokens().next();
    const Material* material = in.currentMaterial(keyword);
    in.expectOpen(keyword);
    in.expectKeyword("obj_file");
    const Token nameToken = in.tokens().next();
    if (nameToken.kind != Token::Kind::Word) in.fail(nameToken, "expected a file name after 'obj_file', found " + describe(nameToken));
    const std::string name(nameToken.text);
    // The course opens it from the working directory; a scene kept beside its meshes works
    // from anywhere: the scene's own directory first, then the working directory.
    std::string path = name;
    if (name[0] != '/') {
        const size_t slash = in.tokens().fileName().rfind('/');
        const std::string besideScene = slash == std::string::npos ? name : in.tokens().fileName().substr(0, slash + 1) + name;
        struct stat st {};
        path = ::stat(besideScene.c_str(), &st) == 0 ? besideScene : name;
    }
    ObjMesh mesh;
    try {
        mesh = loadObj(path);
    } catch (const InputError& e) {
        in.fail(nameToken, e.what());
    }
    in.expectClose(keyword);
    Group& group = in.scene().groups.emplace_back(static_cast<int>(mesh.faces.size()));
    // The triangles share the mesh's vertices (indices, not copies), and are made in parallel.
    MeshTriangles& triangles = in.scene().meshes.emplace_back(std::move(mesh.vertices), mesh.faces, material);
    releaseMemory(mesh.faces);  // each triangle has its corners' indices now: 12 MB a million
    for (size_t i = 0; i < triangles.size(); ++i) group.addObject(static_cast<int>(i), &triangles[i]);
    in.scene().backFacesPossible = true;
    return group;
}

}  // namespace

namespace rules {
extern const ObjectRule triangle_mesh{"TriangleMesh", "mesh := TriangleMesh { obj_file NAME }", parseTriangleMesh};
}  // namespace rules

}  // namespace rt
