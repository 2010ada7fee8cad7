#include "raytracer/nearest_first.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>

namespace rt {

namespace {

// An unsigned key that orders as the double does (0 and -0 alike).
uint64_t orderedKey(double d) {
    const uint64_t bits = std::bit_cast<uint64_t>(d + 0.0);  // -0 + 0 is +0
    return bits >> 63 ? ~bits : bits | (uint64_t{1} << 63);
}

}  // namespace

std::vector<uint32_t> nearestFirstOrder(const std::vector<double>& depths) {
    const size_t n = depths.size();
    struct Item {
        uint64_t key;
        uint32_t index;
    };
    std::vector<Item> items(n);
    if (n < (size_t{1} << 14)) {
        // Few: the radix sort's tables would cost more than a comparison sort.
        for (size_t i = 0; i < n; ++i) items[i] = {orderedKey(depths[i]), static_cast<uint32_t>(i)};
        std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.key < b.key; });
        std::vector<uint32_t> order(n);
        for (size_t i = 0; i < n; ++i) order[i] = items[i].index;
        return order;
    }
    std::vector<Item> spare(n);
    constexpr int kDigitBits = 16, kPasses = 64 / kDigitBits;
    constexpr size_t kBuckets = size_t{1} << kDigitBits;
    // Every pass's histogram in one read of the keys.
    std::vector<std::array<uint32_t, kPasses>> counts(kBuckets, std::array<uint32_t, kPasses>{});
    for (size_t i = 0; i < n; ++i) {
        const uint64_t key = orderedKey(depths[i]);
        items[i] = {key, static_cast<uint32_t>(i)};
        for (int pass = 0; pass < kPasses; ++pass) ++counts[(key >> (pass * kDigitBits)) & (kBuckets - 1)][pass];
    }
    for (int pass = 0; pass < kPasses; ++pass) {
        const int shift = pass * kDigitBits;
        if (n == 0 || counts[(items[0].key >> shift) & (kBuckets - 1)][pass] == n) continue;  // one digit for all
        std::vector<uint32_t> next(kBuckets);
        uint32_t sum = 0;
        for (size_t b = 0; b < kBuckets; ++b) {
            next[b] = sum;
            sum += counts[b][pass];
        }
        for (const Item& item : items) spare[next[(item.key >> shift) & (kBuckets - 1)]++] = item;
        items.swap(spare);
    }
    std::vector<uint32_t> order(n);
    for (size_t i = 0; i < n; ++i) order[i] = items[i].index;
    return order;
}

}  // namespace rt
