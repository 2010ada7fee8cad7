// The shared text machinery of the Embree scene readers (embree_scene_text.h).

#include "embree_scene_text.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace embree_baseline {

void fail(const std::string& msg) {
    std::fprintf(stderr, "embree_baseline: error: %s\n", msg.c_str());
    std::exit(1);
}

// The mapped file

MappedFile::MappedFile(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail("cannot open '" + path + "': " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0) fail("cannot stat '" + path + "'");
    m_size = static_cast<size_t>(st.st_size);
    if (m_size > 0) {
        void* p = ::mmap(nullptr, m_size, PROT_READ, MAP_PRIVATE, fd, 0);
        if (p == MAP_FAILED) fail("cannot map '" + path + "': " + std::strerror(errno));
        m_data = static_cast<const char*>(p);
    }
    ::close(fd);
}

MappedFile::~MappedFile() {
    if (m_data) ::munmap(const_cast<char*>(m_data), m_size);
}

void MappedFile::release(const char* from, const char* to) const {
    const uintptr_t page = static_cast<uintptr_t>(::sysconf(_SC_PAGESIZE));
    const uintptr_t lo = (reinterpret_cast<uintptr_t>(from) + page - 1) & ~(page - 1);
    const uintptr_t hi = reinterpret_cast<uintptr_t>(to) & ~(page - 1);
    if (hi > lo) ::madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_DONTNEED);
}

// Numbers

// Correctly rounded for the common case (at most 15 significant digits and a power of
// ten up to 22: one exact operation, Clinger's fast path), std::from_chars otherwise.
double parseNumber(std::string_view t) {
    static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                        1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                        1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    const char* p = t.data();
    const char* e = p + t.size();
    bool negative = false;
    if (p < e && (*p == '-' || *p == '+')) negative = *p++ == '-';
    uint64_t mantissa = 0;
    int digits = 0, exponent = 0;
    bool any = false;
    for (; p < e && unsigned(*p - '0') < 10; ++p) {
        any = true;
        if (mantissa || *p != '0') ++digits;
        mantissa = mantissa * 10 + unsigned(*p - '0');
    }
    if (p < e && *p == '.') {
        for (++p; p < e && unsigned(*p - '0') < 10; ++p) {
            any = true;
            if (mantissa || *p != '0') ++digits;
            mantissa = mantissa * 10 + unsigned(*p - '0');
            --exponent;
        }
    }
    if (any && p < e && (*p == 'e' || *p == 'E')) {
        const char* q = p + 1;
        bool negExp = false;
        if (q < e && (*q == '-' || *q == '+')) negExp = *q++ == '-';
        int x = 0;
        bool expDigits = false;
        for (; q < e && unsigned(*q - '0') < 10; ++q) {
            expDigits = true;
            if (x < 100000) x = x * 10 + int(*q - '0');
        }
        if (expDigits) {
            exponent += negExp ? -x : x;
            p = q;
        }
    }
    if (any && p == e && digits <= 15 && exponent >= -22 && exponent <= 22) {
        double v = static_cast<double>(mantissa);
        v = exponent < 0 ? v / kPow10[-exponent] : v * kPow10[exponent];
        return negative ? -v : v;
    }
    double v = 0;
    const char* b = t.data();
    if (b < e && *b == '+') ++b;
    auto [end, ec] = std::from_chars(b, e, v);
    if (ec != std::errc() || end != e) fail("expected a number, found '" + std::string(t) + "'");
    return v;
}

// int(255 c) clamped to 0..255, decided on the decimal's exact value (as our renderer
// does: 0.2 gives 51 even though the double nearest 0.2 times 255 is a hair above 51).
uint8_t colorByte(std::string_view t) {
    const char* p = t.data();
    const char* e = p + t.size();
    bool negative = false;
    if (p < e && (*p == '-' || *p == '+')) negative = *p++ == '-';
    unsigned __int128 mantissa = 0;
    int digits = 0, exponent = 0;
    bool simple = true;
    for (; p < e && unsigned(*p - '0') < 10; ++p) {
        if (mantissa || *p != '0') ++digits;
        mantissa = mantissa * 10 + unsigned(*p - '0');
    }
    if (p < e && *p == '.')
        for (++p; p < e && unsigned(*p - '0') < 10; ++p) {
            if (mantissa || *p != '0') ++digits;
            mantissa = mantissa * 10 + unsigned(*p - '0');
            --exponent;
        }
    if (p != e || digits > 30) simple = false;  // an exponent or too long: via double
    if (!simple) {
        double v = 255.0 * parseNumber(t);
        if (!(v > 0)) return 0;
        return v >= 255 ? 255 : static_cast<uint8_t>(v);
    }
    if (negative || mantissa == 0) return 0;
    unsigned __int128 scale = 1;
    for (int k = 0; k < -exponent && k < 38; ++k) scale *= 10;
    if (-exponent >= 38) return 0;  // below 1e-8 once the 30 digits are counted
    unsigned __int128 q = mantissa * 255 / scale;
    return q >= 255 ? 255 : static_cast<uint8_t>(q);
}

// The small sections

void readCamera(Cursor& c, CameraFrame& frame, double* tanHalfAngle) {
    c.expect("{");
    Vec3d direction{0, 0, 1}, up{0, 1, 0};
    for (std::string_view t = c.word(); t != "}"; t = c.word()) {
        if (t == "center") frame.center = c.vec3();
        else if (t == "direction") direction = c.vec3();
        else if (t == "up") up = c.vec3();
        else if (t == "size") frame.size = c.number();
        else if (t == "angle" && tanHalfAngle) *tanHalfAngle = std::tan(c.number() * M_PI / 360.0);
        else fail("unknown camera key '" + std::string(t) + "'");
    }
    frame.direction = normalized(direction);
    frame.up = normalized(up - frame.direction * dot(up, frame.direction));
    frame.horizontal = cross(frame.direction, frame.up);
}

BgrBytes readColour(Cursor& c) {
    const uint8_t r = colorByte(c.word()), g = colorByte(c.word()), b = colorByte(c.word());
    return {b, g, r};
}

void readBackground(Cursor& c, BgrBytes& colour) {
    c.expect("{");
    for (std::string_view t = c.word(); t != "}"; t = c.word()) {
        if (t == "color") colour = readColour(c);
        else if (t == "ambientLight") c.vec3();  // no effect on a flat-shaded image
        else fail("unknown Background key '" + std::string(t) + "'");
    }
}

void readMaterials(Cursor& c, std::vector<BgrBytes>& out) {
    c.expect("{");
    for (std::string_view t = c.word(); t != "}"; t = c.word()) {
        if (t == "numMaterials") {
            c.number();
        } else if (t == "PhongMaterial" || t == "Material") {
            c.expect("{");
            BgrBytes colour{255, 255, 255};  // white unless given
            for (std::string_view k = c.word(); k != "}"; k = c.word()) {
                if (k == "diffuseColor") colour = readColour(c);
                else if (k == "specularColor") c.vec3();  // no effect without lights
                else if (k == "exponent") c.number();
                else fail("unknown material key '" + std::string(k) + "'");
            }
            out.push_back(colour);
        } else {
            fail("unknown Materials entry '" + std::string(t) + "'");
        }
    }
}

}  // namespace embree_baseline
