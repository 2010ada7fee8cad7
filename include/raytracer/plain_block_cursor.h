#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string_view>

#include "raytracer/scene_number.h"

namespace rt::plain_block {

// What the readers of plainly written blocks (plain_sphere_block.h, plain_quadric_block.h)
// share: a cursor over one block's bytes that reads its words, spaces, braces and plain
// decimals exactly as the tokenizer and parseSceneNumber would.

// The tokenizer's spaces and token ends (tokenizer.cpp), by table: this looks at every byte of
// a large scene.
enum : uint8_t { kOther = 0, kSpace = 1, kBrace = 2, kDigit = 4 };
constexpr std::array<uint8_t, 256> makeClasses() {
    std::array<uint8_t, 256> classes{};
    for (unsigned char c : {' ', '\t', '\r', '\n', '\f', '\v'}) classes[c] = kSpace;
    classes[static_cast<unsigned char>('{')] = kBrace;
    classes[static_cast<unsigned char>('}')] = kBrace;
    for (unsigned char c = '0'; c <= '9'; ++c) classes[c] = kDigit;
    return classes;
}
inline constexpr std::array<uint8_t, 256> kClasses = makeClasses();

// A cursor over one block, which ends at its first '}' (last): every loop below stops there,
// since '}' is no digit, space or letter, so none needs to look for the end of the text.
class Cursor {
public:
    Cursor(const char* p, const char* last) : m_p(p), m_last(last) {}

    const char* position() const { return m_p; }
    // Whether the block has been read to its closing brace (spaces before it allowed).
    bool atClose() {
        optionalSpaces();
        return m_p == m_last;
    }
    // The offset just past the closing brace in text.
    size_t endIn(std::string_view text) const { return static_cast<size_t>(m_last + 1 - text.data()); }

    // At least one space.
    bool spaces() {
        if (!is(kSpace)) return false;
        optionalSpaces();
        return true;
    }
    // Spaces, maybe none (around braces, which are tokens of their own).
    void optionalSpaces() {
        while (is(kSpace)) ++m_p;
    }
    bool brace(char c) {
        if (*m_p != c) return false;
        ++m_p;
        return true;
    }
    // The word, then a space.
    bool word(std::string_view w) {
        if (static_cast<size_t>(m_last - m_p) <= w.size() || std::string_view(m_p, w.size()) != w) return false;
        m_p += w.size();
        return is(kSpace);
    }
    // A plain decimal (scanPlainDecimal: at most 15 digits in all, leading zeros too; rarer
    // spellings go to the rules), ending at a space or a brace. (It cannot run past the
    // block's closing brace, which is no part of a number.)
    bool number(SceneNumber& out) {
        const char* const end = scanPlainDecimal(m_p, m_last + 1, out);
        if (!end) return false;
        m_p = end;
        return is(kSpace) || is(kBrace);
    }

private:
    bool is(uint8_t kind) const { return kClasses[static_cast<unsigned char>(*m_p)] == kind; }

    const char* m_p;
    const char* m_last;
};

// A plain block is short: its '}' within this many bytes after the keyword, or the rules read it.
inline constexpr size_t kLongestPlainBlock = 256;

// A cursor at the first word inside the block whose keyword starts at offset in text, if it is
// keyword '{' and the block's '}' is near (within kLongestPlainBlock bytes).
inline std::optional<Cursor> openBlock(std::string_view text, size_t offset, std::string_view keyword) {
    if (text.substr(offset, keyword.size()) != keyword) return std::nullopt;
    const char* const from = text.data() + offset + keyword.size();
    const size_t window = std::min(kLongestPlainBlock, text.size() - offset - keyword.size());
    const char* const last = static_cast<const char*>(std::memchr(from, '}', window));
    if (!last) return std::nullopt;
    Cursor c(from, last);
    c.optionalSpaces();
    if (!c.brace('{')) return std::nullopt;
    c.optionalSpaces();
    return c;
}

}  // namespace rt::plain_block
