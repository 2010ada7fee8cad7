#include "raytracer/plain_run.h"

namespace rt::plain_run {

size_t materialIndexEnd(std::string_view text, size_t at, size_t materialCount, int32_t& index) {
    constexpr size_t npos = std::string_view::npos;
    if (!wordAt(text, at, "MaterialIndex")) return npos;
    size_t p = at + 13;
    if (p == text.size() || !isSpace(text[p])) return npos;
    while (p < text.size() && isSpace(text[p])) ++p;
    const size_t digits = p;
    uint64_t value = 0;
    while (p < text.size() && text[p] >= '0' && text[p] <= '9' && p - digits < 10) value = value * 10 + static_cast<uint64_t>(text[p++] - '0');
    if (p == digits || p - digits > 9 || !endsToken(text, p) || value >= materialCount) return npos;
    index = static_cast<int32_t>(value);
    return p;
}

std::vector<size_t> partStarts(std::string_view text, size_t from, std::initializer_list<std::string_view> keywords) {
    std::vector<size_t> starts{from};
    const size_t rest = text.size() - from;
    const int parts = preparationParts(rest, size_t{1} << 20);  // a megabyte each at least
    // The first of keywords standing alone at or after at.
    auto firstKeyword = [&](size_t at) {
        size_t first = std::string_view::npos;
        for (const std::string_view keyword : keywords) {
            for (size_t k = at; k < first;) {
                k = text.find(keyword, k);
                if (k == std::string_view::npos || k >= first) break;
                if (isSpace(text[k - 1]) && endsToken(text, k + keyword.size())) {
                    first = k;
                    break;
                }
                k += keyword.size();
            }
        }
        return first;
    };
    for (int part = 1; part < parts; ++part) {
        const size_t at = partBegin(rest, parts, part) + from;
        if (at <= starts.back()) continue;
        const size_t start = firstKeyword(at);
        if (start == std::string_view::npos) break;
        starts.push_back(start);
    }
    return starts;
}

}  // namespace rt::plain_run
