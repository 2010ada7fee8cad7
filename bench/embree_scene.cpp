// The Embree baseline's scene reader: a memory-mapped file, the small sections read
// in order, the top-level Group's body read in parallel chunks.
//
// Why the body can be split anywhere: in a valid scene the words `Sphere` and
// `MaterialIndex` are only ever keywords, and the current material is one value for
// the whole file (it persists across nested groups, as in the course's parser), so a
// chunk needs to know nothing of what came before it except that value, which a
// prefix pass over the chunks supplies afterwards. A chunk starts at the first token
// boundary at or after its nominal start and owns every token that starts before its
// nominal end; a sphere owned by it may be finished past that end.

#include "embree_scene.h"

#include "embree_scene_text.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <string_view>

namespace embree_baseline {

namespace {

// The Group Body, read in parallel

constexpr uint32_t kInherited = std::numeric_limits<uint32_t>::max();

struct ChunkResult {
    std::vector<CameraSphere> spheres;
    std::vector<uint32_t> material;  // kInherited: the material current before the chunk
    uint32_t lastMaterial = kInherited;
    const char* sectionAfterGroup = nullptr;  // a top-level keyword met in this chunk
    double farthestBehind = -std::numeric_limits<double>::infinity();
    double largestRadius = 0;
};

bool isSectionKeyword(std::string_view t) {
    return t == "OrthographicCamera" || t == "Background" || t == "Materials";
}

void readChunk(const char* from, const char* to, const char* fileEnd, const CameraFrame& cam,
               ChunkResult& out) {
    Cursor c{from, fileEnd};
    uint32_t material = kInherited;
    for (;;) {
        std::string_view t = c.next();
        if (t.empty() || t.data() >= to) break;
        if (t.size() == 6 && t == "Sphere") {
            Vec3d centre;
            double radius = 1;
            std::string_view k = c.next();  // "{"
            for (k = c.next(); !k.empty() && k != "}"; k = c.next()) {
                if (k == "center") {
                    centre.x = parseNumber(c.next());
                    centre.y = parseNumber(c.next());
                    centre.z = parseNumber(c.next());
                } else if (k == "radius") {
                    radius = parseNumber(c.next());
                }
            }
            const Vec3d q = centre - cam.center;
            const double z = dot(q, cam.direction);
            out.spheres.push_back({static_cast<float>(dot(q, cam.horizontal)),
                                   static_cast<float>(dot(q, cam.up)), static_cast<float>(z),
                                   static_cast<float>(radius)});
            out.material.push_back(material);
            out.farthestBehind = std::max(out.farthestBehind, radius - z);
            out.largestRadius = std::max(out.largestRadius, radius);
        } else if (t.size() == 13 && t == "MaterialIndex") {
            material = static_cast<uint32_t>(parseNumber(c.next()));
            out.lastMaterial = material;
        } else if (isSectionKeyword(t)) {
            out.sectionAfterGroup = t.data();
            break;
        }
    }
}

// Reads the top-level Group that starts at `from`; returns where the scene's next
// section starts, or nullptr at the end of the file.
const char* readGroupBody(const MappedFile& file, const char* from, int threads,
                          SceneDescription& scene, uint32_t& currentMaterial) {
    const size_t bytes = static_cast<size_t>(file.end() - from);
    const size_t chunkBytes = std::max<size_t>(size_t(1) << 20, bytes / (64 * size_t(threads)));
    const size_t nChunks = std::max<size_t>(1, (bytes + chunkBytes - 1) / chunkBytes);
    std::vector<ChunkResult> chunks(nChunks);
    auto boundary = [&](size_t k) {
        if (k == 0) return from;
        if (k >= nChunks) return file.end();
        // The start of a token: never split a word between two chunks.
        return tokenBoundaryFrom(from + k * chunkBytes, file.end());
    };
    tbb::parallel_for(tbb::blocked_range<size_t>(0, nChunks, 1),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t k = r.begin(); k != r.end(); ++k) {
                              const char* lo = boundary(k);
                              const char* hi = boundary(k + 1);
                              readChunk(lo, hi, file.end(), scene.camera, chunks[k]);
                              file.release(lo, hi);
                          }
                      });

    // The material current at each chunk's start, and where each chunk's spheres go.
    const char* next = nullptr;
    std::vector<size_t> offset(nChunks + 1, 0);
    std::vector<uint32_t> inherited(nChunks, currentMaterial);
    for (size_t k = 0; k < nChunks; ++k) {
        offset[k + 1] = offset[k] + chunks[k].spheres.size();
        if (chunks[k].lastMaterial != kInherited) currentMaterial = chunks[k].lastMaterial;
        if (k + 1 < nChunks) inherited[k + 1] = currentMaterial;
        scene.farthestBehind = std::max(scene.farthestBehind, chunks[k].farthestBehind);
        scene.largestRadius = std::max(scene.largestRadius, chunks[k].largestRadius);
        if (chunks[k].sectionAfterGroup) {
            next = chunks[k].sectionAfterGroup;
            for (size_t j = k + 1; j < nChunks; ++j) offset[j + 1] = offset[j];
            break;
        }
    }
    const size_t first = scene.spheres.size();
    scene.spheres.resize(first + offset[nChunks]);
    scene.sphereMaterial.resize(first + offset[nChunks]);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, nChunks, 1),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t k = r.begin(); k != r.end(); ++k) {
                              const size_t n = offset[k + 1] - offset[k];
                              ChunkResult& ch = chunks[k];
                              std::copy_n(ch.spheres.data(), n,
                                          scene.spheres.data() + first + offset[k]);
                              uint32_t* m = scene.sphereMaterial.data() + first + offset[k];
                              for (size_t i = 0; i < n; ++i)
                                  m[i] = ch.material[i] == kInherited ? inherited[k]
                                                                      : ch.material[i];
                              ch = ChunkResult();  // give the memory back as we go
                          }
                      });
    return next;
}

}  // namespace

SceneDescription readScene(const std::string& path, int threads) {
    MappedFile file(path);
    SceneDescription scene;
    scene.farthestBehind = -std::numeric_limits<double>::infinity();
    bool haveCamera = false;
    uint32_t currentMaterial = 0;
    Cursor c{file.begin(), file.end()};
    for (std::string_view t = c.next(); !t.empty(); t = c.next()) {
        if (t == "OrthographicCamera") {
            readCamera(c, scene.camera, nullptr);
            haveCamera = true;
        } else if (t == "Background") {
            readBackground(c, scene.background);
        } else if (t == "Materials") {
            readMaterials(c, scene.materials);
        } else if (t == "Group") {
            if (!haveCamera) {
                // The spheres are moved into the camera's frame as they are read, so a
                // camera written after the Group is read first.
                const char* at = static_cast<const char*>(
                    memmem(t.data(), static_cast<size_t>(file.end() - t.data()),
                           "OrthographicCamera", 18));
                if (!at) fail("the scene has no 'OrthographicCamera'");
                Cursor ahead{at + 18, file.end()};
                readCamera(ahead, scene.camera, nullptr);
                haveCamera = true;
            }
            const char* next = readGroupBody(file, t.data(), threads, scene, currentMaterial);
            if (!next) break;
            c.p = next;
        } else {
            fail("unexpected '" + std::string(t) + "' at the top level of the scene");
        }
    }
    if (!haveCamera) fail("the scene has no 'OrthographicCamera'");
    if (scene.materials.empty()) scene.materials.push_back({255, 255, 255});
    for (uint32_t& m : scene.sphereMaterial)
        if (m >= scene.materials.size()) fail("material index " + std::to_string(m) + " is out of range");
    return scene;
}

}  // namespace embree_baseline
