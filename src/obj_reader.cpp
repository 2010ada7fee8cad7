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

// The words of one line, with their columns (from 1).
struct Word {
    std::string_view text;
    int column;
};

std::vector<Word> wordsOf(std::string_view line) {
    std::vector<Word> words;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && isSpace(line[i])) ++i;
        const size_t start = i;
        while (i < line.size() && !isSpace(line[i])) ++i;
        if (i > start) words.push_back({line.substr(start, i - start), static_cast<int>(start) + 1});
    }
    return words;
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
    struct FaceRef {
        long long index;
        int line, column;
    };
    std::vector<FaceRef> refs;
    int lineNumber = 0;
    size_t pos = 0;
    while (pos <= text.size()) {
        size_t end = text.find('\n', pos);
        if (end == std::string_view::npos) end = text.size();
        const std::string_view line = text.substr(pos, end - pos);
        ++lineNumber;
        auto fail = [&](int column, const std::string& message) -> void {
            throw ParseError(SourceLoc{fileName, lineNumber, column}, message);
        };
        const std::vector<Word> words = wordsOf(line);
        if (!words.empty() && words[0].text[0] != '#') {
            const Word& kind = words[0];
            if (kind.text == "v") {
                if (words.size() != 4)
                    fail(words.size() < 4 ? static_cast<int>(line.size()) + 1 : words[4].column,
                         "a vertex line is 'v x y z', found " + std::to_string(words.size() - 1) + " numbers");
                SceneNumber c[3];
                for (int k = 0; k < 3; ++k) {
                    const Word& w = words[static_cast<size_t>(k) + 1];
                    const NumberStatus status = parseSceneNumber(w.text, c[k]);
                    if (status != NumberStatus::Ok)
                        fail(w.column, "expected a number in a vertex, found " + quoted(w.text));
                    if (!isGeometryMagnitude(c[k].value))
                        fail(w.column, "vertex coordinate " + quoted(w.text) +
                                           " is out of range: geometry is limited to magnitudes from 1e-100 to 1e100 (or 0)");
                }
                mesh.vertices.add(SceneVec3(c[0], c[1], c[2]));
            } else if (kind.text == "f") {
                if (words.size() != 4)
                    fail(words.size() < 4 ? static_cast<int>(line.size()) + 1 : words[4].column,
                         "a face line is 'f i j k' (a triangle), found " + std::to_string(words.size() - 1) +
                             " indices");
                for (int k = 1; k <= 3; ++k) {
                    const Word& w = words[static_cast<size_t>(k)];
                    const std::string_view first = w.text.substr(0, w.text.find('/'));
                    long long index = 0;
                    const auto [p, ec] = std::from_chars(first.data(), first.data() + first.size(), index);
                    if (ec != std::errc() || p != first.data() + first.size() || index < 1)
                        fail(w.column, "expected a vertex index from 1 in a face, found " + quoted(w.text));
                    refs.push_back({index, lineNumber, w.column});
                }
            } else {
                fail(kind.column, "expected 'v', 'f' or a '#' comment, found " + quoted(kind.text));
            }
        }
        pos = end + 1;
    }
    mesh.faces.reserve(refs.size() / 3);
    for (size_t k = 0; k < refs.size(); k += 3) {
        std::array<uint32_t, 3> face{};
        for (size_t j = 0; j < 3; ++j) {
            const FaceRef& r = refs[k + j];
            if (static_cast<unsigned long long>(r.index) > mesh.vertices.size())
                throw ParseError(SourceLoc{fileName, r.line, r.column},
                                 "vertex index " + std::to_string(r.index) + " is out of range: the file has " +
                                     std::to_string(mesh.vertices.size()) + " vertices");
            face[j] = static_cast<uint32_t>(r.index - 1);
        }
        mesh.faces.push_back(face);
    }
    return mesh;
}

ObjMesh loadObj(const std::string& path) { return parseObj(readTextFile(path, "mesh"), path); }

}  // namespace rt
