#include "raytracer/plain_sphere_block.h"

#include <bit>
#include <cstdint>
#include <cstring>

#include "raytracer/plain_block_cursor.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
    // (Converted as signed, one instruction: it is below 10^15.)
    const double value = static_cast<double>(static_cast<int64_t>(significand)) / kExactPowersOfTen[fraction];
    // The sign by its bit, not a branch: half the numbers of a random scene are negative.
    out = std::bit_cast<double>(std::bit_cast<uint64_t>(value) | static_cast<uint64_t>(negative) << 63);
    return true;
}

// The spelling of a generator's every block up to its first number, read at once.
constexpr char kUsualOpening[] = "Sphere { center ";
static_assert(sizeof kUsualOpening - 1 == 16);
constexpr char kUsualRadius[] = " radius ";
static_assert(sizeof kUsualRadius - 1 == 8);

#if defined(__SSE2__)
// The usual block, "Sphere { center x y z radius r }" with single spaces, its numbers within 64
// bytes,
// read without following it byte by byte: where its spaces, digits and points are, as bits of
// 64-bit masks, say where every number starts and ends at once, so the four are read side by side
// rather than each after the one before (a chain of loads and counts that otherwise sets the
// pace). Each number must be a whole token of Cursor::number's (a sign, digits and at most one
// point, at most 15 digits, at most 7 before the point), read to the same double as fastNumber
// does; anything else is left to readFast. At least 16 + 64 + 18 bytes from keyword are readable.
struct ByteMasks {
    uint64_t spaces = 0, digits = 0, points = 0;  // bit i: byte i is ' ', '0'-'9', '.'
};
ByteMasks masksOf(const char* p) {
    ByteMasks m;
    for (int i = 0; i < 4; ++i) {
        const __m128i bytes = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16 * i));
        const __m128i fromZero = _mm_sub_epi8(bytes, _mm_set1_epi8('0'));
        const __m128i digit = _mm_cmpeq_epi8(_mm_min_epu8(fromZero, _mm_set1_epi8(9)), fromZero);
        const int shift = 16 * i;
        m.spaces |= static_cast<uint64_t>(static_cast<uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(bytes, _mm_set1_epi8(' '))))) << shift;
        m.digits |= static_cast<uint64_t>(static_cast<uint32_t>(_mm_movemask_epi8(digit))) << shift;
        m.points |= static_cast<uint64_t>(static_cast<uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(bytes, _mm_set1_epi8('.'))))) << shift;
    }
    return m;
}

// The number that is exactly bytes [start, end) of the window at k (end < 64).
[[gnu::always_inline]] inline bool tokenNumber(const char* k, const ByteMasks& m, int start, int end, double& out) {
    const char sign = k[start];
    const bool negative = sign == '-';
    start += (sign == '-') | (sign == '+');
    const int length = end - start;
    if (length < 1 || length > 16) return false;
    const uint64_t token = ((uint64_t{1} << length) - 1) << start;
    const uint64_t point = m.points & token;
    if (((m.digits | point) & token) != token || (point & (point - 1)) != 0) return false;  // digits, one point at most
    const char* const p = k + start;
    const int whole = point ? std::countr_zero(point) - start : length;
    const int count = point ? length - 1 : length;
    if (count == 0 || count > 15 || (point && whole > 7)) return false;
    // The digits without the point, eight to a word (the point, if any, is before the eighth).
    const uint64_t before = point ? (uint64_t{1} << (8 * whole)) - 1 : ~uint64_t{0};
    const uint64_t first = (load8(p) & before) | (load8(p + 1) & ~before);
    uint64_t significand = digitsValue(first, count < 8 ? count : 8);
    if (count > 8) significand = significand * kPowersOfTen[count - 8] + digitsValue(load8(p + 8 + (point != 0)), count - 8);
    const double value = static_cast<double>(static_cast<int64_t>(significand)) / kExactPowersOfTen[point ? count - whole : 0];
    out = std::bit_cast<double>(std::bit_cast<uint64_t>(value) | static_cast<uint64_t>(negative) << 63);
    return true;
}

bool readUsual(const char* const keyword, PlainSphere& out) {
    if (std::memcmp(keyword, kUsualOpening, 16) != 0) return false;
    const char* const k = keyword + 16;  // the window: x y z " radius " r " }"
    const ByteMasks m = masksOf(k);
    uint64_t spaces = m.spaces;
    int ends[5];  // of x, y, z, "radius", r: each at a space
    for (int& e : ends) {
        e = std::countr_zero(spaces);  // 64 if there is none
        spaces &= spaces - 1;
    }
    if (ends[4] > 62 || ends[3] != ends[2] + 7 || std::memcmp(k + ends[2], kUsualRadius, 8) != 0 || k[ends[4] + 1] != '}')
        return false;
    const bool numbers = tokenNumber(k, m, 0, ends[0], out.center[0]) &
                         tokenNumber(k, m, ends[0] + 1, ends[1], out.center[1]) &
                         tokenNumber(k, m, ends[1] + 1, ends[2], out.center[2]) &
                         tokenNumber(k, m, ends[3] + 1, ends[4], out.radius);
    if (!numbers || !(out.radius > 0)) return false;
    out.end = static_cast<size_t>(16 + ends[4] + 2);
    return true;
}
#endif

// readPlainSphere where at least kLongestPlainBlock + 32 bytes follow the keyword (every block
// but the last few of a file), so that no load passes the text's end: the grammar of
// readPlainSphereBlock, read straight through, its '}' within the same window. The usual
// spellings (single spaces, kUsualOpening, kUsualRadius) take a shortcut to the same place.
bool readFast(const char* const keyword, PlainSphere& out) {
#if defined(__SSE2__)
    if (readUsual(keyword, out)) return true;
#endif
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
