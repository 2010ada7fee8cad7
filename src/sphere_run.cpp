#include "raytracer/sphere_run.h"

#include "raytracer/parallel_parts.h"

namespace rt {

namespace {

// The tokenizer's spaces (tokenizer.cpp).
bool isSpace(char c) { return c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
bool endsToken(std::string_view text, size_t at) {
    return at == text.size() || isSpace(text[at]) || text[at] == '{' || text[at] == '}';
}
// Whether the token at `at` is exactly word.
bool wordAt(std::string_view text, size_t at, std::string_view word) {
    return text.substr(at, word.size()) == word && endsToken(text, at + word.size());
}

// Reads the run into run (whose vector may have room already).
void readInto(SphereRun& run, std::string_view text, size_t from, size_t until, size_t materialCount) {
    size_t at = from;
    for (;;) {
        while (at < text.size() && isSpace(text[at])) ++at;
        if (at == until) {
            run.reachedUntil = true;
            break;
        }
        if (wordAt(text, at, "Sphere")) {
            const auto block = readPlainSphereBlock(text, at);
            if (!block) break;
            run.spheres.push_back({block->centerValue(), block->radius.value, run.material, at});
            at = block->end;
        } else if (wordAt(text, at, "MaterialIndex")) {
            // "MaterialIndex" digits: at most 9 of them (the rules take up to 2e9), in range.
            size_t p = at + 13;
            if (p == text.size() || !isSpace(text[p])) break;
            while (p < text.size() && isSpace(text[p])) ++p;
            const size_t digits = p;
            uint64_t index = 0;
            while (p < text.size() && text[p] >= '0' && text[p] <= '9' && p - digits < 10) index = index * 10 + static_cast<uint64_t>(text[p++] - '0');
            if (p == digits || p - digits > 9 || !endsToken(text, p) || index >= materialCount) break;
            run.material = static_cast<int32_t>(index);
            at = p;
        } else {
            break;
        }
    }
    run.stop = at;
}

}  // namespace

SphereRun readSphereRun(std::string_view text, size_t from, size_t until, size_t materialCount) {
    SphereRun run;
    readInto(run, text, from, until, materialCount);
    return run;
}

SphereRunParts readSphereRunInParts(std::string_view text, size_t from, size_t materialCount) {
    SphereRunParts result;
    const size_t rest = text.size() - from;
    const int parts = preparationParts(rest, size_t{1} << 20);  // a megabyte each at least
    result.starts.push_back(from);
    for (int part = 1; part < parts; ++part) {
        // The first "Sphere" token after this part's share begins (a guess the caller checks).
        size_t at = partBegin(rest, parts, part) + from;
        if (at <= result.starts.back()) continue;
        for (;;) {
            at = text.find("Sphere", at);
            if (at == std::string_view::npos) break;
            if (isSpace(text[at - 1]) && endsToken(text, at + 6)) break;
            at += 6;
        }
        if (at == std::string_view::npos) break;
        result.starts.push_back(at);
    }
    const size_t count = result.starts.size();
    result.runs.resize(count);
    // Room for a sphere every 64 bytes (a line of a large scene is about that), allocated on
    // this thread: what a thread of its own allocates stays resident in its malloc arena.
    for (size_t p = 0; p < count; ++p)
        result.runs[p].spheres.reserve(((p + 1 < count ? result.starts[p + 1] : text.size()) - result.starts[p]) / 64 + 16);
    runParts(static_cast<int>(count), [&](int part) {
        const size_t p = static_cast<size_t>(part);
        readInto(result.runs[p], text, result.starts[p], p + 1 < count ? result.starts[p + 1] : std::string_view::npos,
                 materialCount);
    });
    return result;
}

}  // namespace rt
