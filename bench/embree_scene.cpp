// The Embree baseline's scene reader: a memory-mapped file, the small sections read
// in order, the top-level Group's body read in parallel chunks.
//
// Why the body can be split anywhere: in a valid scene the words `Sphere` and
// `MaterialIndex` are only ever keywords, and the current material is one value for
// the whole file (it persists across nested groups, as in the course's parser), so a
// chunk needs to know nothing of what came before it except that value, which a
// prefix pass over the chunks supplies afterwards. A chunk starts at the first token
// boundary at or after its nominal start and owns every token that starts before its
// nominal end; a sphere owned by it may be finished past that end.

#include "embree_scene.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string_view>

namespace embree_baseline {

namespace {

[[noreturn]] void fail(const std::string& msg) {
    std::fprintf(stderr, "embree_baseline: error: %s\n", msg.c_str());
    std::exit(1);
}

// Memory-Mapped File

class MappedFile {
public:
    explicit MappedFile(const std::string& path) {
        int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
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
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;
    ~MappedFile() {
        if (m_data) ::munmap(const_cast<char*>(m_data), m_size);
    }

    const char* begin() const { return m_data; }
    const char* end() const { return m_data + m_size; }
    size_t size() const { return m_size; }

    // Drops the whole pages inside [from, to) from this process's memory once they have
    // been read, so that a large scene is not counted in the peak once it is parsed.
    // A later read of them faults them in again from the page cache.
    void release(const char* from, const char* to) const {
        const uintptr_t page = static_cast<uintptr_t>(::sysconf(_SC_PAGESIZE));
        uintptr_t lo = (reinterpret_cast<uintptr_t>(from) + page - 1) & ~(page - 1);
        uintptr_t hi = reinterpret_cast<uintptr_t>(to) & ~(page - 1);
        if (hi > lo) ::madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_DONTNEED);
    }

private:
    const char* m_data = nullptr;
    size_t m_size = 0;
};

// Tokens: words separated by white space; braces are tokens of their own

enum : uint8_t { kWord = 0, kSpace = 1, kBrace = 2 };
constexpr std::array<uint8_t, 256> makeClasses() {
    std::array<uint8_t, 256> c{};
    for (unsigned char s : {' ', '\t', '\r', '\n', '\f', '\v'}) c[s] = kSpace;
    c[static_cast<unsigned char>('{')] = kBrace;
    c[static_cast<unsigned char>('}')] = kBrace;
    return c;
}
constexpr std::array<uint8_t, 256> kClasses = makeClasses();
inline uint8_t classOf(char c) { return kClasses[static_cast<unsigned char>(c)]; }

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
};

}  // namespace

// Numbers (also used by embree_world_scene.cpp)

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

namespace {

Vec3d operator-(const Vec3d& a, const Vec3d& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3d scaled(const Vec3d& a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(const Vec3d& a, const Vec3d& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3d cross(const Vec3d& a, const Vec3d& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
Vec3d normalized(const Vec3d& a) { return scaled(a, 1.0 / std::sqrt(dot(a, a))); }

// The Small Sections, read in order

class SectionReader {
public:
    explicit SectionReader(Cursor& c) : m_c(c) {}

    std::string_view word() {
        std::string_view t = m_c.next();
        if (t.empty()) fail("unexpected end of the scene file");
        return t;
    }
    void expect(std::string_view w) {
        std::string_view t = word();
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
    BgrBytes colour() {
        uint8_t r = colorByte(word()), g = colorByte(word()), b = colorByte(word());
        return {b, g, r};
    }

    void camera(CameraFrame& frame) {
        expect("{");
        Vec3d direction{0, 0, 1}, up{0, 1, 0};
        for (std::string_view t = word(); t != "}"; t = word()) {
            if (t == "center") frame.center = vec3();
            else if (t == "direction") direction = vec3();
            else if (t == "up") up = vec3();
            else if (t == "size") frame.size = number();
            else fail("unknown camera key '" + std::string(t) + "'");
        }
        frame.direction = normalized(direction);
        frame.up = normalized(up - scaled(frame.direction, dot(up, frame.direction)));
        frame.horizontal = cross(frame.direction, frame.up);
    }

    void background(BgrBytes& colourOut) {
        expect("{");
        for (std::string_view t = word(); t != "}"; t = word()) {
            if (t == "color") colourOut = colour();
            else if (t == "ambientLight") vec3();  // no effect on a flat-shaded image
            else fail("unknown Background key '" + std::string(t) + "'");
        }
    }

    void materials(std::vector<BgrBytes>& out) {
        expect("{");
        for (std::string_view t = word(); t != "}"; t = word()) {
            if (t == "numMaterials") {
                number();
            } else if (t == "PhongMaterial" || t == "Material") {
                expect("{");
                BgrBytes c{255, 255, 255};  // white unless given
                for (std::string_view k = word(); k != "}"; k = word()) {
                    if (k == "diffuseColor") c = colour();
                    else fail("unknown material key '" + std::string(k) + "'");
                }
                out.push_back(c);
            } else {
                fail("unknown Materials entry '" + std::string(t) + "'");
            }
        }
    }

private:
    Cursor& m_c;
};

// The Group Body, read in parallel

constexpr uint32_t kInherited = std::numeric_limits<uint32_t>::max();

struct ChunkResult {
    std::vector<CameraSphere> spheres;
    std::vector<uint32_t> material;  // kInherited: the material current before the chunk
    uint32_t lastMaterial = kInherited;
    const char* sectionAfterGroup = nullptr;  // a top-level keyword met in this chunk
    double farthestBehind = -std::numeric_limits<double>::infinity();
    double largestRadius = 0;
};

bool isSectionKeyword(std::string_view t) {
    return t == "OrthographicCamera" || t == "Background" || t == "Materials";
}

void readChunk(const char* from, const char* to, const char* fileEnd, const CameraFrame& cam,
               ChunkResult& out) {
    Cursor c{from, fileEnd};
    uint32_t material = kInherited;
    for (;;) {
        std::string_view t = c.next();
        if (t.empty() || t.data() >= to) break;
        if (t.size() == 6 && t == "Sphere") {
            Vec3d centre;
            double radius = 1;
            std::string_view k = c.next();  // "{"
            for (k = c.next(); !k.empty() && k != "}"; k = c.next()) {
                if (k == "center") {
                    centre.x = parseNumber(c.next());
                    centre.y = parseNumber(c.next());
                    centre.z = parseNumber(c.next());
                } else if (k == "radius") {
                    radius = parseNumber(c.next());
                }
            }
            const Vec3d q = centre - cam.center;
            const double z = dot(q, cam.direction);
            out.spheres.push_back({static_cast<float>(dot(q, cam.horizontal)),
                                   static_cast<float>(dot(q, cam.up)), static_cast<float>(z),
                                   static_cast<float>(radius)});
            out.material.push_back(material);
            out.farthestBehind = std::max(out.farthestBehind, radius - z);
            out.largestRadius = std::max(out.largestRadius, radius);
        } else if (t.size() == 13 && t == "MaterialIndex") {
            material = static_cast<uint32_t>(parseNumber(c.next()));
            out.lastMaterial = material;
        } else if (isSectionKeyword(t)) {
            out.sectionAfterGroup = t.data();
            break;
        }
    }
}

// Reads the top-level Group that starts at `from`; returns where the scene's next
// section starts, or nullptr at the end of the file.
const char* readGroupBody(const MappedFile& file, const char* from, int threads,
                          SceneDescription& scene, uint32_t& currentMaterial) {
    const size_t bytes = static_cast<size_t>(file.end() - from);
    const size_t chunkBytes = std::max<size_t>(size_t(1) << 20, bytes / (64 * size_t(threads)));
    const size_t nChunks = std::max<size_t>(1, (bytes + chunkBytes - 1) / chunkBytes);
    std::vector<ChunkResult> chunks(nChunks);
    auto boundary = [&](size_t k) {
        if (k == 0) return from;
        if (k >= nChunks) return file.end();
        const char* p = from + k * chunkBytes;
        // Move to the start of a token: never split a word between two chunks.
        while (p < file.end() && classOf(p[-1]) == kWord && classOf(*p) == kWord) ++p;
        return p;
    };
    tbb::parallel_for(tbb::blocked_range<size_t>(0, nChunks, 1),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t k = r.begin(); k != r.end(); ++k) {
                              const char* lo = boundary(k);
                              const char* hi = boundary(k + 1);
                              readChunk(lo, hi, file.end(), scene.camera, chunks[k]);
                              file.release(lo, hi);
                          }
                      });

    // The material current at each chunk's start, and where each chunk's spheres go.
    const char* next = nullptr;
    std::vector<size_t> offset(nChunks + 1, 0);
    std::vector<uint32_t> inherited(nChunks, currentMaterial);
    for (size_t k = 0; k < nChunks; ++k) {
        offset[k + 1] = offset[k] + chunks[k].spheres.size();
        if (chunks[k].lastMaterial != kInherited) currentMaterial = chunks[k].lastMaterial;
        if (k + 1 < nChunks) inherited[k + 1] = currentMaterial;
        scene.farthestBehind = std::max(scene.farthestBehind, chunks[k].farthestBehind);
        scene.largestRadius = std::max(scene.largestRadius, chunks[k].largestRadius);
        if (chunks[k].sectionAfterGroup) {
            next = chunks[k].sectionAfterGroup;
            for (size_t j = k + 1; j < nChunks; ++j) offset[j + 1] = offset[j];
            break;
        }
    }
    const size_t first = scene.spheres.size();
    scene.spheres.resize(first + offset[nChunks]);
    scene.sphereMaterial.resize(first + offset[nChunks]);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, nChunks, 1),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t k = r.begin(); k != r.end(); ++k) {
                              const size_t n = offset[k + 1] - offset[k];
                              ChunkResult& ch = chunks[k];
                              std::copy_n(ch.spheres.data(), n,
                                          scene.spheres.data() + first + offset[k]);
                              uint32_t* m = scene.sphereMaterial.data() + first + offset[k];
                              for (size_t i = 0; i < n; ++i)
                                  m[i] = ch.material[i] == kInherited ? inherited[k]
                                                                      : ch.material[i];
                              ch = ChunkResult();  // give the memory back as we go
                          }
                      });
    return next;
}

}  // namespace

SceneDescription readScene(const std::string& path, int threads) {
    MappedFile file(path);
    SceneDescription scene;
    scene.farthestBehind = -std::numeric_limits<double>::infinity();
    bool haveCamera = false;
    uint32_t currentMaterial = 0;
    Cursor c{file.begin(), file.end()};
    SectionReader reader(c);
    for (std::string_view t = c.next(); !t.empty(); t = c.next()) {
        if (t == "OrthographicCamera") {
            reader.camera(scene.camera);
            haveCamera = true;
        } else if (t == "Background") {
            reader.background(scene.background);
        } else if (t == "Materials") {
            reader.materials(scene.materials);
        } else if (t == "Group") {
            if (!haveCamera) {
                // The spheres are moved into the camera's frame as they are read, so a
                // camera written after the Group is read first.
                const char* at = static_cast<const char*>(
                    memmem(t.data(), static_cast<size_t>(file.end() - t.data()),
                           "OrthographicCamera", 18));
                if (!at) fail("the scene has no 'OrthographicCamera'");
                Cursor ahead{at + 18, file.end()};
                SectionReader(ahead).camera(scene.camera);
                haveCamera = true;
            }
            const char* next = readGroupBody(file, t.data(), threads, scene, currentMaterial);
            if (!next) break;
            c.p = next;
        } else {
            fail("unexpected '" + std::string(t) + "' at the top level of the scene");
        }
    }
    if (!haveCamera) fail("the scene has no 'OrthographicCamera'");
    if (scene.materials.empty()) scene.materials.push_back({255, 255, 255});
    for (uint32_t& m : scene.sphereMaterial)
        if (m >= scene.materials.size()) fail("material index " + std::to_string(m) + " is out of range");
    return scene;
}

}  // namespace embree_baseline
