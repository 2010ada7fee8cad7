#include "raytracer/obj_reader.h"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "raytracer/diagnostics.h"
#include "raytracer/text_file.h"

namespace rt {

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// The first words of one line, with their columns (from 1), and how many there are in all:
// a line of the course's subset has at most four, and the fifth is where an error points.
struct Word {
    std::string_view text;
    int column;
};

struct LineWords {
    static constexpr size_t kKept = 5;
    Word word[kKept];
    size_t count = 0;
};

void wordsOf(std::string_view line, LineWords& words) {
    words.count = 0;
    size_t i = 0;
    const size_t n = line.size();
    while (i < n) {
        while (i < n && isSpace(line[i])) ++i;
        const size_t start = i;
        while (i < n && !isSpace(line[i])) ++i;
        if (i > start) {
            if (words.count < LineWords::kKept)
                words.word[words.count] = {line.substr(start, i - start), static_cast<int>(start) + 1};
            ++words.count;
        }
    }
}

std::string quoted(std::string_view text) {
    std::string out = "'";
    for (const char c : text.substr(0, 40)) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u >= 0x7f) {
            static const char* hex = "0123456789abcdef";
            out += "\\x";
            out += hex[u >> 4];
            out += hex[u & 15];
        } else {
            out += c;
        }
    }
    if (text.size() > 40) out += "...";
    return out + "'";
}

}  // namespace

ObjMesh parseObj(std::string_view text, const std::string& fileName) {
    ObjMesh mesh;
    // A face may name a vertex given further down: indices past the vertices read so far are
    // checked at the end, in file order (rare; in range ones are checked as they come).
    struct FaceRef {
        long long index;
        int line, column;
    };
    std::vector<FaceRef> forward;
    // Most lines are short: a guess at the counts saves most of the vectors' regrowth.
    mesh.vertices.reserve(text.size() / 64);
    mesh.faces.reserve(text.size() / 32);
    LineWords words;
    int lineNumber = 0;
    size_t pos = 0;
    while (pos <= text.size()) {
        const void* newline = std::memchr(text.data() + pos, '\n', text.size() - pos);
        const size_t end = newline ? static_cast<size_t>(static_cast<const char*>(newline) - text.data()) : text.size();
        const std::string_view line = text.substr(pos, end - pos);
        ++lineNumber;
        auto fail = [&](int column, const std::string& message) -> void {
            throw ParseError(SourceLoc{fileName, lineNumber, column}, message);
        };
        wordsOf(line, words);
        if (words.count > 0 && words.word[0].text[0] != '#') {
            const Word& kind = words.word[0];
            if (kind.text == "v") {
                if (words.count != 4)
                    fail(words.count < 4 ? static_cast<int>(line.size()) + 1 : words.word[4].column,
                         "a vertex line is 'v x y z', found " + std::to_string(words.count - 1) + " numbers");
                SceneNumber c[3];
                for (int k = 0; k < 3; ++k) {
                    const Word& w = words.word[static_cast<size_t>(k) + 1];
                    const NumberStatus status = parseSceneNumber(w.text, c[k]);
                    if (status != NumberStatus::Ok)
                        fail(w.column, "expected a number in a vertex, found " + quoted(w.text));
                    if (!isGeometryMagnitude(c[k].value))
                        fail(w.column, "vertex coordinate " + quoted(w.text) +
                                           " is out of range: geometry is limited to magnitudes from 1e-100 to 1e100 (or 0)");
                }
                mesh.vertices.add(SceneVec3(c[0], c[1], c[2]));
            } else if (kind.text == "f") {
                if (words.count != 4)
                    fail(words.count < 4 ? static_cast<int>(line.size()) + 1 : words.word[4].column,
                         "a face line is 'f i j k' (a triangle), found " + std::to_string(words.count - 1) +
                             " indices");
                std::array<uint32_t, 3> face{};
                for (size_t k = 1; k <= 3; ++k) {
                    const Word& w = words.word[k];
                    const std::string_view first = w.text.substr(0, w.text.find('/'));
                    long long index = 0;
                    const auto [p, ec] = std::from_chars(first.data(), first.data() + first.size(), index);
                    if (ec != std::errc() || p != first.data() + first.size() || index < 1)
                        fail(w.column, "expected a vertex index from 1 in a face, found " + quoted(w.text));
                    if (static_cast<unsigned long long>(index) > mesh.vertices.size())
                        forward.push_back({index, lineNumber, w.column});
                    face[k - 1] = index <= static_cast<long long>(UINT32_MAX) ? static_cast<uint32_t>(index - 1) : 0;
                }
                mesh.faces.push_back(face);
            } else {
                fail(kind.column, "expected 'v', 'f' or a '#' comment, found " + quoted(kind.text));
            }
        }
        pos = end + 1;
    }
    for (const FaceRef& r : forward)
        if (static_cast<unsigned long long>(r.index) > mesh.vertices.size())
            throw ParseError(SourceLoc{fileName, r.line, r.column},
                             "vertex index " + std::to_string(r.index) + " is out of range: the file has " +
                                 std::to_string(mesh.vertices.size()) + " vertices");
    return mesh;
}

ObjMesh loadObj(const std::string& path) { return parseObj(readTextFile(path, "mesh"), path); }

}  // namespace rt
