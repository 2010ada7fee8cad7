// The text machinery both Embree scene readers share (embree_scene.cpp for the
// orthographic sphere scenes, embree_world_scene.cpp for the other paths): the mapped
// file, the tokens, the numbers, and the small sections every scene starts with.
//
// Lenient, as the readers are: valid scenes only; where a reader cannot go on it prints
// one line and exits with status 1.

#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "embree_scene.h"

namespace embree_baseline {

[[noreturn]] void fail(const std::string& msg);

// A decimal number, correctly rounded to double; exits with an error if it is not one.
double parseNumber(std::string_view token);
// int(255 c) clamped to 0..255, decided on the decimal's exact value.
uint8_t colorByte(std::string_view token);

// A read-only mapping of a whole file.
class MappedFile {
public:
    explicit MappedFile(const std::string& path);
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;
    ~MappedFile();

    const char* begin() const { return m_data; }
    const char* end() const { return m_data + m_size; }
    size_t size() const { return m_size; }

    // Drops the whole pages inside [from, to) from this process's memory once they have
    // been read, so that a large scene is not counted in the peak once it is parsed.
    // A later read of them faults them in again from the page cache.
    void release(const char* from, const char* to) const;

private:
    const char* m_data = nullptr;
    size_t m_size = 0;
};

// Tokens: words separated by white space; braces are tokens of their own.
enum : uint8_t { kWord = 0, kSpace = 1, kBrace = 2 };
constexpr std::array<uint8_t, 256> makeCharacterClasses() {
    std::array<uint8_t, 256> c{};
    for (unsigned char s : {' ', '\t', '\r', '\n', '\f', '\v'}) c[s] = kSpace;
    c[static_cast<unsigned char>('{')] = kBrace;
    c[static_cast<unsigned char>('}')] = kBrace;
    return c;
}
inline constexpr std::array<uint8_t, 256> kCharacterClasses = makeCharacterClasses();
inline uint8_t classOf(char c) { return kCharacterClasses[static_cast<unsigned char>(c)]; }

// The first token boundary at or after p (p itself if no word goes on across it).
inline const char* tokenBoundaryFrom(const char* p, const char* end) {
    while (p < end && classOf(p[-1]) == kWord && classOf(*p) == kWord) ++p;
    return p;
}

struct Cursor {
    const char* p;
    const char* end;

    // The next token, or an empty view at the end of the text.
    std::string_view next() {
        while (p < end && classOf(*p) == kSpace) ++p;
        const char* start = p;
        if (p == end) return {p, 0};
        if (classOf(*p) == kBrace) {
            ++p;
        } else {
            while (p < end && classOf(*p) == kWord) ++p;
        }
        return {start, static_cast<size_t>(p - start)};
    }
    // The next token; the end of the text is an error.
    std::string_view word() {
        const std::string_view t = next();
        if (t.empty()) fail("unexpected end of the scene file");
        return t;
    }
    void expect(std::string_view w) {
        const std::string_view t = word();
        if (t != w) fail("expected '" + std::string(w) + "', found '" + std::string(t) + "'");
    }
    double number() { return parseNumber(word()); }
    Vec3d vec3() {
        Vec3d v;
        v.x = number();
        v.y = number();
        v.z = number();
        return v;
    }
};

inline Vec3d operator-(Vec3d a, Vec3d b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3d operator*(Vec3d a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline double dot(Vec3d a, Vec3d b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3d cross(Vec3d a, Vec3d b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline Vec3d normalized(Vec3d a) { return a * (1.0 / std::sqrt(dot(a, a))); }

// The sections, each after its keyword. A camera's frame is orthonormalised as our
// renderer does; `tanHalfAngle` receives a perspective camera's tan(angle / 2), and an
// `angle` is an error where it is null (the orthographic-only reader).
void readCamera(Cursor& c, CameraFrame& frame, double* tanHalfAngle);
BgrBytes readColour(Cursor& c);
void readBackground(Cursor& c, BgrBytes& colour);
void readMaterials(Cursor& c, std::vector<BgrBytes>& out);  // int(255 c) of each diffuse colour

}  // namespace embree_baseline
