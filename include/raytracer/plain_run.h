#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string_view>
#include <vector>

#include "raytracer/parallel_parts.h"

namespace rt::plain_run {

// The machinery of the readers of runs of plainly written blocks (sphere_run.h,
// quadric_run.h): a run is a group's items from one offset, blocks of the kinds a reader knows
// and "MaterialIndex n" lines, read without the tokenizer until the first item that is anything
// else; a long run is read in parts on threads of their own, each starting at one of the
// blocks' keywords found after its share of the text (a guess the caller checks: a part counts
// only if the one before ended exactly where it starts).

// The tokenizer's spaces (tokenizer.cpp).
inline bool isSpace(char c) { return c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
inline bool endsToken(std::string_view text, size_t at) {
    return at == text.size() || isSpace(text[at]) || text[at] == '{' || text[at] == '}';
}
// Whether the token at `at` (at most text.size()) is exactly word, a literal: compared inline,
// without a call, since a run looks at every token of a large scene.
template <size_t N>
bool wordAt(std::string_view text, size_t at, const char (&word)[N]) {
    constexpr size_t n = N - 1;
    return text.size() - at >= n && __builtin_memcmp(text.data() + at, word, n) == 0 && endsToken(text, at + n);
}

// Where the line "MaterialIndex n" at `at` ends, with index set to n, if it is plain (at most
// 9 digits: the rules take up to 2e9) and in range; npos otherwise.
size_t materialIndexEnd(std::string_view text, size_t at, size_t materialCount, int32_t& index);

// Reads the run at from (until offset until, npos: no limit) into run, which has members
// material (in effect: -1 before the run's first MaterialIndex), stop (where it stopped) and
// reachedUntil. readBlock(at) reads the block at at into run (with run.material) and returns
// its end, or npos if there is no plain block of its kinds there.
template <typename Run, typename ReadBlock>
void readRun(Run& run, std::string_view text, size_t from, size_t until, size_t materialCount,
             const ReadBlock& readBlock) {
    size_t at = from;
    for (;;) {
        while (at < text.size() && isSpace(text[at])) ++at;
        if (at == until) {
            run.reachedUntil = true;
            break;
        }
        size_t end = readBlock(at);
        if (end == std::string_view::npos) end = materialIndexEnd(text, at, materialCount, run.material);
        if (end == std::string_view::npos) break;
        at = end;
    }
    run.stop = at;
}

// Where the parts of the run at from start (from first): after each part's share of the text,
// the first of keywords standing as a token of its own.
std::vector<size_t> partStarts(std::string_view text, size_t from, std::initializer_list<std::string_view> keywords);

// The run at from in parts: starts (partStarts) and each part's run. reserve(run, bytes) makes
// room in a part's run for a part of that many bytes, on this thread: what a thread of its own
// allocates stays resident in its malloc arena.
template <typename Run, typename Reserve, typename ReadBlock>
void readRunInParts(std::vector<size_t>& starts, std::vector<Run>& runs, std::string_view text, size_t from,
                    size_t materialCount, std::initializer_list<std::string_view> keywords, const Reserve& reserve,
                    const ReadBlock& readBlock) {
    starts = partStarts(text, from, keywords);
    const size_t count = starts.size();
    runs.resize(count);
    auto until = [&](size_t p) { return p + 1 < count ? starts[p + 1] : std::string_view::npos; };
    for (size_t p = 0; p < count; ++p) reserve(runs[p], (p + 1 < count ? starts[p + 1] : text.size()) - starts[p]);
    runParts(static_cast<int>(count), [&](int part) {
        const size_t p = static_cast<size_t>(part);
        Run& run = runs[p];
        readRun(run, text, starts[p], until(p), materialCount, [&](size_t at) { return readBlock(run, at); });
    });
}

}  // namespace rt::plain_run
