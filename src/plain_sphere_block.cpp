#include "raytracer/plain_sphere_block.h"

#include <bit>
#include <cstdint>
#include <cstring>

#include "raytracer/plain_block_cursor.h"

namespace rt {

using plain_block::Cursor;

namespace {

using plain_block::kBrace;
using plain_block::kClasses;
using plain_block::kLongestPlainBlock;
using plain_block::kSpace;

// Eight digits at a time (the SWAR technique of Lemire's fast_float,
// parse_eight_digits_unrolled), on the bytes of a little-endian load: the first byte is the
// lowest.
static_assert(std::endian::native == std::endian::little, "the digit words are read little-endian");
uint64_t load8(const char* p) {
    uint64_t w;
    std::memcpy(&w, p, 8);
    return w;
}
// How many of the word's bytes, from the first, are digits: 0 to 8. A byte is a digit iff its
// high nibble is 3 and adding 6 keeps it so (0x30..0x39). A carry out of a byte (0xfa and up,
// no digit) changes only the bytes after the first that is no digit, which do not count.
int leadingDigits(uint64_t w) {
    constexpr uint64_t kHigh = 0xF0F0F0F0F0F0F0F0, kThrees = 0x3030303030303030, kSixes = 0x0606060606060606;
    const uint64_t noDigit = ((w & kHigh) ^ kThrees) | (((w + kSixes) & kHigh) ^ kThrees);
    return noDigit ? std::countr_zero(noDigit) >> 3 : 8;
}
// The value of the word's first n digits (1 to 8). Subtracting '0' from every byte borrows only
// upwards, out of bytes after the digits, which the shift then drops; the digits move to the top
// bytes, below them zeros: the n digits read as eight with leading zeros.
uint64_t digitsValue(uint64_t w, int n) {
    uint64_t v = (w - 0x3030303030303030) << (8 * (8 - n));
    v = v * 10 + (v >> 8);  // pairs of digits
    return (((v & 0x000000FF000000FF) * (100 + (1000000ULL << 32))) +
            (((v >> 16) & 0x000000FF000000FF) * (1 + (10000ULL << 32)))) >> 32;
}
constexpr uint64_t kPowersOfTen[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000};

// Cursor::number's numbers with at most 7 digits before the point and 15 in all (every number of
// a generated scene), to the same double: the significand below 10^15, so exact, divided by an
// exact power of ten, one rounding (Clinger's fast path). The digits are read as one word
// without the point: its bytes up to the point, then those one further on (a second word only
// past eight digits). At least 18 bytes from p are readable.
[[gnu::always_inline]] inline bool fastNumber(const char*& p, double& out) {
    const char sign = *p;
    const bool negative = sign == '-';
    p += (sign == '-') | (sign == '+');
    const uint64_t w = load8(p);
    const int whole = leadingDigits(w);
    if (whole == 8) return false;  // longer numbers: Cursor::number
    uint64_t significand = 0;
    int fraction = 0;
    const char* end = p + whole;
    if (*end == '.') {
        const uint64_t before = (uint64_t{1} << (8 * whole)) - 1;  // the bytes before the point
        const uint64_t digits = (w & before) | (load8(p + 1) & ~before);
        int count = leadingDigits(digits);
        if (count < 8) {
            if (count) significand = digitsValue(digits, count);
        } else {
            const uint64_t more = load8(p + 9);  // digits 8 on (the point is before the eighth)
            const int extra = leadingDigits(more);
            if (extra == 8) return false;
            significand = digitsValue(digits, 8);
            if (extra) significand = significand * kPowersOfTen[extra] + digitsValue(more, extra);
            count += extra;
        }
        fraction = count - whole;
        end = p + count + 1;
    } else if (whole) {
        significand = digitsValue(w, whole);
    }
    p = end;
    if (whole + fraction == 0 || !(kClasses[static_cast<unsigned char>(*p)] & (kSpace | kBrace))) return false;
    const double value = static_cast<double>(significand) / kExactPowersOfTen[fraction];
    // The sign by its bit, not a branch: half the numbers of a random scene are negative.
    out = std::bit_cast<double>(std::bit_cast<uint64_t>(value) | static_cast<uint64_t>(negative) << 63);
    return true;
}

// The spelling of a generator's every block up to its first number, read at once.
constexpr char kUsualOpening[] = "Sphere { center ";
static_assert(sizeof kUsualOpening - 1 == 16);
constexpr char kUsualRadius[] = " radius ";
static_assert(sizeof kUsualRadius - 1 == 8);

// readPlainSphere where at least kLongestPlainBlock + 32 bytes follow the keyword (every block
// but the last few of a file), so that no load passes the text's end: the grammar of
// readPlainSphereBlock, read straight through, its '}' within the same window. The usual
// spellings (single spaces, kUsualOpening, kUsualRadius) take a shortcut to the same place.
bool readFast(const char* const keyword, PlainSphere& out) {
    const char* p = keyword + 6;
    const char* const limit = p + kLongestPlainBlock;  // where the window of the '}' ends
    auto isSpace = [](char c) { return kClasses[static_cast<unsigned char>(c)] == kSpace; };
    auto optionalSpaces = [&] {
        while (p < limit && isSpace(*p)) ++p;
    };
    auto spaces = [&] {
        if (!isSpace(*p)) return false;
        optionalSpaces();
        return p < limit;
    };
    // spaces(), a single one at once. (Each step from a place before limit reads at most 26
    // bytes past it, within the 32 readable.)
    auto gap = [&] {
        if (p < limit && *p == ' ' && !isSpace(p[1])) {
            ++p;
            return true;
        }
        return spaces();
    };
    auto word = [&](const char (&w)[7]) {
        if (std::memcmp(p, w, 6) != 0) return false;
        p += 6;
        return true;
    };
    if (std::memcmp(keyword, kUsualOpening, 16) == 0 && !isSpace(keyword[16])) {
        p = keyword + 16;
    } else {
        if (std::memcmp(keyword, "Sphere", 6) != 0) return false;
        optionalSpaces();
        if (*p != '{') return false;
        ++p;
        optionalSpaces();
        if (p >= limit || !word("center") || !spaces()) return false;
    }
    if (!fastNumber(p, out.center[0])) return false;
    for (int i = 1; i < 3; ++i)
        if (!gap() || !fastNumber(p, out.center[i])) return false;
    if (p < limit && std::memcmp(p, kUsualRadius, 8) == 0 && !isSpace(p[8])) {
        p += 8;
    } else if (!spaces() || !word("radius") || !spaces()) {
        return false;
    }
    if (!fastNumber(p, out.radius) || !(out.radius > 0)) return false;
    optionalSpaces();
    if (p >= limit || *p != '}') return false;
    out.end = static_cast<size_t>(p + 1 - keyword);
    return true;
}

}  // namespace

bool readPlainSphere(std::string_view text, size_t offset, PlainSphere& out) {
    if (offset <= text.size() && text.size() - offset >= 6 + kLongestPlainBlock + 32 && readFast(text.data() + offset, out)) {
        out.end += offset;
        return true;
    }
    // Near the end of the text, or not plain: the general reader says which.
    const auto block = readPlainSphereBlock(text, offset);
    if (!block) return false;
    out.center = block->centerValue();
    out.radius = block->radius.value;
    out.end = block->end;
    return true;
}

std::optional<PlainSphereBlock> readPlainSphereBlock(std::string_view text, size_t offset) {
    std::optional<Cursor> c = plain_block::openBlock(text, offset, "Sphere");
    if (!c) return std::nullopt;
    PlainSphereBlock block;
    if (!c->word("center")) return std::nullopt;
    for (SceneNumber& x : block.center)
        if (!c->spaces() || !c->number(x)) return std::nullopt;
    if (!c->spaces() || !c->word("radius") || !c->spaces() || !c->number(block.radius) || !(block.radius.value > 0))
        return std::nullopt;
    if (!c->atClose()) return std::nullopt;
    block.end = c->endIn(text);
    return block;
}

}  // namespace rt
