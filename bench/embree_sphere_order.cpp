#include "embree_sphere_order.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace embree_baseline {

uint32_t spreadBits(uint32_t v) {
    v &= 0x3ff;
    v = (v | (v << 16)) & 0x030000ff;
    v = (v | (v << 8)) & 0x0300f00f;
    v = (v | (v << 4)) & 0x030c30c3;
    v = (v | (v << 2)) & 0x09249249;
    return v;
}

namespace {

struct Box {
    float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                   std::numeric_limits<float>::max()};
    float hi[3] = {std::numeric_limits<float>::lowest(), std::numeric_limits<float>::lowest(),
                   std::numeric_limits<float>::lowest()};
    void add(const CameraSphere& s) {
        const float c[3] = {s.x, s.y, s.z};
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], c[a]);
            hi[a] = std::max(hi[a], c[a]);
        }
    }
    void add(const Box& b) {
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], b.lo[a]);
            hi[a] = std::max(hi[a], b.hi[a]);
        }
    }
};

struct KeyIndex {
    uint32_t key, index;
};

constexpr int kDigitBits = 10;
constexpr uint32_t kBuckets = 1u << kDigitBits;

// One stable counting pass of an LSD radix sort over blocks in parallel.
void radixPass(const std::vector<KeyIndex>& in, std::vector<KeyIndex>& out, int shift,
               size_t blocks) {
    const size_t n = in.size(), per = (n + blocks - 1) / blocks;
    std::vector<std::array<uint32_t, kBuckets>> counts(blocks);
    tbb::parallel_for(size_t(0), blocks, [&](size_t b) {
        std::array<uint32_t, kBuckets>& c = counts[b];
        c.fill(0);
        const size_t end = std::min(n, (b + 1) * per);
        for (size_t i = b * per; i < end; ++i) ++c[(in[i].key >> shift) & (kBuckets - 1)];
    });
    uint32_t sum = 0;  // exclusive prefix over (digit, block)
    for (uint32_t d = 0; d < kBuckets; ++d)
        for (size_t b = 0; b < blocks; ++b) {
            const uint32_t c = counts[b][d];
            counts[b][d] = sum;
            sum += c;
        }
    tbb::parallel_for(size_t(0), blocks, [&](size_t b) {
        std::array<uint32_t, kBuckets>& c = counts[b];
        const size_t end = std::min(n, (b + 1) * per);
        for (size_t i = b * per; i < end; ++i) out[c[(in[i].key >> shift) & (kBuckets - 1)]++] = in[i];
    });
}

}  // namespace

void sortSpheresByMortonCode(SceneDescription& scene) {
    const size_t n = scene.spheres.size();
    if (n < 2) return;
    const CameraSphere* s = scene.spheres.data();
    const Box box = tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, n, 1 << 14), Box(),
        [&](const tbb::blocked_range<size_t>& r, Box b) {
            for (size_t i = r.begin(); i != r.end(); ++i) b.add(s[i]);
            return b;
        },
        [](Box a, const Box& b) {
            a.add(b);
            return a;
        });
    float scale[3];
    for (int a = 0; a < 3; ++a) {
        const float extent = box.hi[a] - box.lo[a];
        scale[a] = extent > 0 ? 1023.0f / extent : 0.0f;
    }
    std::vector<KeyIndex> keys(n), tmp(n);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1 << 14),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t i = r.begin(); i != r.end(); ++i) {
                              const uint32_t x = uint32_t((s[i].x - box.lo[0]) * scale[0]);
                              const uint32_t y = uint32_t((s[i].y - box.lo[1]) * scale[1]);
                              const uint32_t z = uint32_t((s[i].z - box.lo[2]) * scale[2]);
                              keys[i] = {spreadBits(x) | spreadBits(y) << 1 | spreadBits(z) << 2,
                                         uint32_t(i)};
                          }
                      });
    const size_t blocks = std::clamp<size_t>(n / (1 << 16), 1, 64);
    radixPass(keys, tmp, 0, blocks);
    radixPass(tmp, keys, kDigitBits, blocks);
    radixPass(keys, tmp, 2 * kDigitBits, blocks);
    keys = std::vector<KeyIndex>();

    std::vector<CameraSphere> spheres(n);
    std::vector<uint32_t> material(n);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1 << 14),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t i = r.begin(); i != r.end(); ++i) {
                              spheres[i] = s[tmp[i].index];
                              material[i] = scene.sphereMaterial[tmp[i].index];
                          }
                      });
    scene.spheres.swap(spheres);
    scene.sphereMaterial.swap(material);
}

}  // namespace embree_baseline
