#include "raytracer/obj_reader.h"

#include <cerrno>
#include <algorithm>
#include <charconv>
#include <optional>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "raytracer/diagnostics.h"
#include "raytracer/parallel_parts.h"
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

namespace {

// The fast path of parseObj for a file of plain lines, in parallel parts: each part counts its
// vertex and face lines first, so that all parse straight into their place in one mesh. It
// reports nothing: at anything else (a line parseObj would refuse or that is not the plain
// form, an index out of range, a number of more than 18 characters, whose exact value might
// need the process-wide store of long decimals) it gives up, and parseObj, in one pass, finds
// and reports the first error with its line and column, exactly as ever.
class ParallelObjParser {
public:
    explicit ParallelObjParser(std::string_view text) : m_text(text) {}

    std::optional<ObjMesh> parse() {
        const size_t n = m_text.size();
        const int parts = preparationParts(n, size_t{1} << 20);
        // Part p covers the lines that start in [cut[p], cut[p + 1]).
        std::vector<size_t> cut(static_cast<size_t>(parts) + 1, n);
        cut[0] = 0;
        for (int p = 1; p < parts; ++p) {
            const size_t at = std::max(partBegin(n, parts, p), cut[static_cast<size_t>(p) - 1]);
            const void* newline = at < n ? std::memchr(m_text.data() + at, '\n', n - at) : nullptr;
            cut[static_cast<size_t>(p)] = newline ? static_cast<size_t>(static_cast<const char*>(newline) - m_text.data()) + 1 : n;
        }
        std::vector<Counts> counts(static_cast<size_t>(parts));
        std::vector<char> ok(static_cast<size_t>(parts), 1);
        runParts(parts, [&](int p) {
            ok[static_cast<size_t>(p)] = count(cut[static_cast<size_t>(p)], cut[static_cast<size_t>(p) + 1], counts[static_cast<size_t>(p)]);
        });
        if (std::find(ok.begin(), ok.end(), 0) != ok.end()) return std::nullopt;
        Counts total;
        std::vector<Counts> first(static_cast<size_t>(parts));
        for (int p = 0; p < parts; ++p) {
            first[static_cast<size_t>(p)] = total;
            total.vertices += counts[static_cast<size_t>(p)].vertices;
            total.faces += counts[static_cast<size_t>(p)].faces;
        }
        if (total.vertices > UINT32_MAX) return std::nullopt;
        ObjMesh mesh;
        mesh.vertices.positions.resize(total.vertices);
        mesh.vertices.exact.resize(total.vertices);
        mesh.faces.resize(total.faces);
        runParts(parts, [&](int p) {
            ok[static_cast<size_t>(p)] = fill(cut[static_cast<size_t>(p)], cut[static_cast<size_t>(p) + 1],
                                              first[static_cast<size_t>(p)], total.vertices, mesh);
        });
        if (std::find(ok.begin(), ok.end(), 0) != ok.end()) return std::nullopt;
        return mesh;
    }

private:
    struct Counts {
        size_t vertices = 0, faces = 0;
    };

    // The next word of the line [at, end), or an empty one at its end.
    std::string_view word(size_t& at, size_t end) const {
        while (at < end && isSpace(m_text[at])) ++at;
        const size_t start = at;
        while (at < end && !isSpace(m_text[at])) ++at;
        return m_text.substr(start, at - start);
    }

    size_t lineEnd(size_t at, size_t end) const {
        const void* newline = std::memchr(m_text.data() + at, '\n', end - at);
        return newline ? static_cast<size_t>(static_cast<const char*>(newline) - m_text.data()) : end;
    }

    // The kind of the line: 'v', 'f', or 0 for a comment or an empty line; false for any other.
    bool kindOf(size_t& at, size_t end, char& kind) const {
        const std::string_view first = word(at, end);
        kind = 0;
        if (first.empty() || first[0] == '#') return true;
        if (first.size() != 1 || (first[0] != 'v' && first[0] != 'f')) return false;
        kind = first[0];
        return true;
    }

    bool count(size_t begin, size_t end, Counts& counts) const {
        for (size_t at = begin; at < end;) {
            const size_t stop = lineEnd(at, end);
            char kind;
            if (!kindOf(at, stop, kind)) return false;
            counts.vertices += kind == 'v';
            counts.faces += kind == 'f';
            at = stop + 1;
        }
        return true;
    }

    // The lines in [begin, end), in one scan of their characters (no search for each line's
    // end: they are short). A word ends at a space, at the line's end or at the part's.
    bool fill(size_t begin, size_t end, Counts next, size_t vertexCount, ObjMesh& mesh) const {
        const char* p = m_text.data() + begin;
        const char* const stop = m_text.data() + end;
        auto skipSpaces = [&] {
            while (p < stop && isSpace(*p)) ++p;
        };
        auto atLineEnd = [&] { return p == stop || *p == '\n'; };
        auto wordEnd = [&] {
            const char* e = p;
            while (e < stop && *e != '\n' && !isSpace(*e)) ++e;
            return e;
        };
        while (p < stop) {
            skipSpaces();
            if (atLineEnd()) {
            } else if (*p == '#') {
                const void* newline = std::memchr(p, '\n', static_cast<size_t>(stop - p));
                p = newline ? static_cast<const char*>(newline) : stop;
            } else if (*p == 'v') {  // counted: the word is "v"
                ++p;
                SceneNumber c[3];
                for (SceneNumber& x : c) {
                    skipSpaces();
                    if (!plainDecimal(p, stop, x)) {
                        const char* const e = wordEnd();
                        const auto w = std::string_view(p, static_cast<size_t>(e - p));
                        if (w.empty() || w.size() > 18 || parseSceneNumber(w, x) != NumberStatus::Ok) return false;
                        p = e;
                    }
                    if (!isGeometryMagnitude(x.value)) return false;
                }
                mesh.vertices.positions[next.vertices] = glm::dvec3(c[0].value, c[1].value, c[2].value);
                mesh.vertices.exact[next.vertices] = {c[0].exact, c[1].exact, c[2].exact};
                ++next.vertices;
            } else {  // 'f', counted likewise
                ++p;
                std::array<uint32_t, 3>& face = mesh.faces[next.faces++];
                for (uint32_t& index : face) {
                    skipSpaces();
                    // Digits (what from_chars takes), then the end of the word or a '/' and
                    // anything up to it; at most 19 digits, which cannot overflow.
                    uint64_t i = 0;
                    int digits = 0;
                    for (; p < stop && *p >= '0' && *p <= '9'; ++p, ++digits) i = i * 10 + static_cast<uint64_t>(*p - '0');
                    if (digits == 0 || digits > 19 || i < 1 || i > vertexCount) return false;
                    if (p < stop && *p == '/') p = wordEnd();
                    if (!atLineEnd() && !isSpace(*p)) return false;
                    index = static_cast<uint32_t>(i - 1);
                }
            }
            skipSpaces();
            if (!atLineEnd()) return false;  // a word too many
            if (p < stop) ++p;  // the newline
        }
        return true;
    }

    // The word at p if it is a plain decimal (scanPlainDecimal) followed by a space, the
    // line's end or the part's: its number exactly as parseSceneNumber reads it, in one scan
    // of its characters, p moved past it. False, p unmoved, for any other word:
    // parseSceneNumber reads those.
    static bool plainDecimal(const char*& p, const char* stop, SceneNumber& out) {
        const char* const end = scanPlainDecimal(p, stop, out);
        if (!end || (end < stop && *end != '\n' && !isSpace(*end))) return false;
        p = end;
        return true;
    }

    std::string_view m_text;
};

}  // namespace

ObjMesh parseObjInParallel(std::string_view text, const std::string& fileName) {
    if (auto mesh = ParallelObjParser(text).parse()) return std::move(*mesh);
    return parseObj(text, fileName);
}

// Mapped rather than copied: a million triangles are 37 MB of text, whose copy and the zeroed
// pages it needs cost a tenth of the parse. A mapping another one's guard leaves unguarded
// (a mesh of a scene itself mapped) could crash at a truncation: then the text is copied.
ObjMesh loadObj(const std::string& path) {
    const MappedTextFile file(path, "mesh");
    if (!file.truncationSafe()) return parseObjInParallel(readTextFile(path, "mesh"), path);
    try {
        ObjMesh mesh = parseObjInParallel(file.text(), path);
        file.checkUnchanged();
        return mesh;
    } catch (...) {
        file.checkUnchanged();  // an error in zeros where the file was cut: say that instead
        throw;
    }
}

}  // namespace rt
