#include "raytracer/morton_order.h"

#include <algorithm>
#include <cmath>

#include "raytracer/parallel_parts.h"

namespace rt {

namespace {

// The 14 low bits of v spread to every third bit ("bit interleaving by magic numbers").
uint64_t spreadBits(uint64_t v) {
    v &= (1 << MortonKeys::kBitsPerAxis) - 1;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
}

}  // namespace

uint64_t MortonKeys::keyOf(const glm::dvec3& p, const glm::dvec3& lo, const glm::dvec3& scale) {
    constexpr double kLastCell = double((1 << kBitsPerAxis) - 1);
    uint64_t key = 0;
    for (int a = 0; a < 3; ++a) {
        double cell = (p[a] - lo[a]) * scale[a];
        cell = std::isnan(cell) ? 0.0 : std::clamp(cell, 0.0, kLastCell);
        key |= spreadBits(static_cast<uint64_t>(cell)) << (2 - a);
    }
    return key;
}

std::vector<uint32_t> mortonOrder(std::vector<uint64_t>& keys, int parts) {
    const size_t n = keys.size();
    std::vector<uint32_t> order(n);
    for (size_t i = 0; i < n; ++i) order[i] = static_cast<uint32_t>(i);
    if (n < (size_t{1} << 12)) {
        // Few: the radix sort's tables would cost more than a comparison sort.
        std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return keys[a] < keys[b]; });
        std::vector<uint64_t> sorted(n);
        for (size_t i = 0; i < n; ++i) sorted[i] = keys[order[i]];
        keys.swap(sorted);
        return order;
    }
    parts = std::max(1, parts);
    constexpr int kDigitBits = 11, kPasses = 4;
    constexpr size_t kBuckets = size_t{1} << kDigitBits;
    std::vector<uint64_t> spareKeys(n);
    std::vector<uint32_t> spareOrder(n);
    // Per part, per bucket: its count, then where its next item goes.
    std::vector<std::vector<uint32_t>> slots(static_cast<size_t>(parts), std::vector<uint32_t>(kBuckets));
    for (int pass = 0; pass < kPasses; ++pass) {
        const int shift = pass * kDigitBits;
        auto digit = [shift](uint64_t key) { return static_cast<size_t>((key >> shift) & (kBuckets - 1)); };
        runParts(parts, [&](int part) {
            std::vector<uint32_t>& count = slots[static_cast<size_t>(part)];
            std::fill(count.begin(), count.end(), 0);
            const size_t end = partBegin(n, parts, part + 1);
            for (size_t i = partBegin(n, parts, part); i < end; ++i) ++count[digit(keys[i])];
        });
        size_t shared = 0;
        for (int part = 0; part < parts; ++part) shared += slots[static_cast<size_t>(part)][digit(keys[0])];
        if (shared == n) continue;  // one digit for all: the pass would move nothing
        uint32_t sum = 0;
        for (size_t b = 0; b < kBuckets; ++b)
            for (int part = 0; part < parts; ++part) {
                const uint32_t c = slots[static_cast<size_t>(part)][b];
                slots[static_cast<size_t>(part)][b] = sum;
                sum += c;
            }
        runParts(parts, [&](int part) {
            std::vector<uint32_t>& next = slots[static_cast<size_t>(part)];
            const size_t end = partBegin(n, parts, part + 1);
            for (size_t i = partBegin(n, parts, part); i < end; ++i) {
                const uint32_t to = next[digit(keys[i])]++;
                spareKeys[to] = keys[i];
                spareOrder[to] = order[i];
            }
        });
        keys.swap(spareKeys);
        order.swap(spareOrder);
    }
    return order;
}

}  // namespace rt
