#include "raytracer/plain_sphere_block.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>

namespace rt {

namespace {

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
constexpr std::array<uint8_t, 256> kClasses = makeClasses();

// A cursor over one block, which ends at its first '}' (last): every loop below stops there,
// since '}' is no digit, space or letter, so none needs to look for the end of the text.
class Cursor {
public:
    Cursor(const char* p, const char* last) : m_p(p), m_last(last) {}

    const char* position() const { return m_p; }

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
    // A plain decimal of at most 15 digits in all (leading zeros too: rarer spellings go to
    // the rules), ending at a space or a brace.
    bool number(SceneNumber& out) {
        bool negative = false;
        if (*m_p == '-' || *m_p == '+') negative = *m_p++ == '-';
        const char* const first = m_p;
        int64_t significand = 0;
        long counted = 0;
        // Digits past the fifteenth are scanned but not accumulated (the number goes to the
        // rules then), so the significand cannot overflow.
        auto digit = [&] {
            if (++counted <= 15) significand = significand * 10 + (*m_p - '0');
            ++m_p;
        };
        while (is(kDigit)) digit();
        const char* const point = m_p;
        int afterPoint = 0;
        if (*m_p == '.') {
            ++m_p;
            while (is(kDigit)) digit();
            afterPoint = static_cast<int>(m_p - point - 1);
        }
        const long digits = (point - first) + afterPoint;
        if (digits == 0 || digits > 15 || !(is(kSpace) || is(kBrace))) return false;
        const double value = static_cast<double>(significand) / kExactPowersOfTen[afterPoint];
        out = SceneNumber(negative ? -value : value,
                          ExactValue::fromDecimal(negative ? -significand : significand, -afterPoint));
        return true;
    }

private:
    bool is(uint8_t kind) const { return kClasses[static_cast<unsigned char>(*m_p)] == kind; }

    const char* m_p;
    const char* m_last;
};

}  // namespace

std::optional<PlainSphereBlock> readPlainSphereBlock(std::string_view text, size_t offset) {
    constexpr std::string_view kKeyword = "Sphere";
    // A plain block is short: its '}' within this many bytes, or the rules read it.
    constexpr size_t kLongestPlainBlock = 256;
    if (text.substr(offset, kKeyword.size()) != kKeyword) return std::nullopt;
    const char* const from = text.data() + offset + kKeyword.size();
    const size_t window = std::min(kLongestPlainBlock, text.size() - offset - kKeyword.size());
    const char* const last = static_cast<const char*>(std::memchr(from, '}', window));
    if (!last) return std::nullopt;
    Cursor c(from, last);
    PlainSphereBlock block;
    c.optionalSpaces();
    if (!c.brace('{')) return std::nullopt;
    c.optionalSpaces();
    if (!c.word("center")) return std::nullopt;
    for (SceneNumber& x : block.center)
        if (!c.spaces() || !c.number(x)) return std::nullopt;
    if (!c.spaces() || !c.word("radius") || !c.spaces() || !c.number(block.radius) || !(block.radius.value > 0))
        return std::nullopt;
    c.optionalSpaces();
    if (c.position() != last) return std::nullopt;
    block.end = static_cast<size_t>(last + 1 - text.data());
    return block;
}

}  // namespace rt
