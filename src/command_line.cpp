#include "raytracer/command_line.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <functional>
#include <string_view>

#include "raytracer/diagnostics.h"
#include "raytracer/exact.h"
#include "raytracer/tga_writer.h"

namespace rt {

namespace {

int parseInt(const std::string& flag, const std::string& what, const std::string& text, int lo,
             int hi) {
    int value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size() || value < lo || value > hi)
        throw UsageError(flag + " expects " + what + " from " + std::to_string(lo) + " to " +
                         std::to_string(hi) + ", got '" + text + "'");
    return value;
}

SceneNumber parseNumber(const std::string& flag, const std::string& text) {
    SceneNumber n;
    const NumberStatus status = parseSceneNumber(text, n);
    if (status != NumberStatus::Ok || !isGeometryMagnitude(n.value))
        throw UsageError(flag + " expects decimal numbers of magnitude 1e-100 to 1e100 (or 0), got '" +
                         text + "'");
    return n;
}

std::string fileName(const std::string& flag, const std::string& what, const std::string& text) {
    if (text.empty()) throw UsageError(flag + " expects " + what + ", got ''");
    return text;
}

bool hasTgaExtension(const std::string& path) {
    const size_t slash = path.rfind('/');
    const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
    if (name.size() < 4) return false;
    std::string ext = name.substr(name.size() - 4);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".tga";
}

struct OptionSpec {
    std::string_view name;
    std::string_view values;  // as the synopsis shows them: "<width> <height>"
    int arity;
    bool required;
    std::string_view help;  // one paragraph: usageText wraps it
    std::function<void(Options&, const std::vector<std::string>&)> apply;
};

const std::array<OptionSpec, 17>& optionTable() {
    static const std::array<OptionSpec, 17> table{{
        {"-input", "<scene.txt>", 1, true, "the scene to render",
         [](Options& o, const auto& v) { o.input = fileName("-input", "a scene file name", v[0]); }},
        {"-size", "<width> <height>", 2, true, "image size in pixels, 1 to 65535 each",
         [](Options& o, const auto& v) {
             o.width = parseInt("-size", "a width", v[0], 1, kMaxTgaDimension);
             o.height = parseInt("-size", "a height", v[1], 1, kMaxTgaDimension);
         }},
        {"-output", "<image.tga>", 1, false, "the colour image: .tga, or any format OpenImageIO writes (.png, .exr, ...)",
         [](Options& o, const auto& v) { o.output = fileName("-output", "an image file name", v[0]); }},
        {"-depth", "<dmin> <dmax> <depth.tga>", 3, false, "the depth image, white at dmin, black at dmax",
         [](Options& o, const auto& v) {
             DepthOutput d{parseNumber("-depth", v[0]), parseNumber("-depth", v[1]),
                           fileName("-depth", "an image file name", v[2])};
             // Compared as the decimals they are: 1 and 1.00000000000000001 are one double.
             if (exact::toRational(d.dmin) == exact::toRational(d.dmax))
                 throw UsageError("-depth needs dmin different from dmax, got " + v[0] + " and " + v[1]);
             o.depth = d;
         }},
        {"-t", "<depth.exr>", 1, false,
         "the ray parameter t of each visible hit as 32-bit floats in one channel Z, "
         "+inf where nothing is hit (.exr, .tif)",
         [](Options& o, const auto& v) {
             const std::string path = fileName("-t", "an image file name", v[0]);
             if (hasTgaExtension(path))
                 throw UsageError("-t writes 32-bit floats, which a .tga cannot hold: use .exr, got '" + path + "'");
             o.rayParameter = path;
         }},
        {"-diff", "<reference> <diff.png>", 2, false,
         "compare the colour image with a reference image: draw where they differ, and "
         "print how many pixels differ and by how much",
         [](Options& o, const auto& v) {
             o.diff = DiffOutput{fileName("-diff", "a reference image name", v[0]),
                                 fileName("-diff", "an image file name", v[1])};
         }},
        {"-normals", "<normals.tga>", 1, false,
         "the normals image: |x|, |y|, |z| of the unit normal at each visible hit, black elsewhere",
         [](Options& o, const auto& v) { o.normals = fileName("-normals", "an image file name", v[0]); }},
        {"-shade_back", "", 0, false, "shade back faces too, with the normal flipped (else they are black)",
         [](Options& o, const auto&) { o.shadeBack = true; }},
        {"-specular_fix", "", 0, false, "multiply the specular term by max(N.L, 0) (the course's optional fix)",
         [](Options& o, const auto&) { o.specularFix = true; }},
        {"-gui", "", 0, false, "accepted for the course's command lines: its OpenGL preview is not part of this program",
         [](Options& o, const auto&) { o.previewFlags = true; }},
        {"-tessellation", "<theta> <phi>", 2, false, "accepted with -gui (the preview's sphere tessellation)",
         [](Options& o, const auto& v) {
             parseInt("-tessellation", "a count", v[0], 1, 1000000);
             parseInt("-tessellation", "a count", v[1], 1, 1000000);
             o.previewFlags = true;
         }},
        {"-gouraud", "", 0, false, "accepted with -gui (the preview's Gouraud shading)",
         [](Options& o, const auto&) { o.previewFlags = true; }},
        {"-threads", "<n>", 1, false, "render threads, 1 to 1024 (default: one per core, but at most one per "
                                      "65536 pixels)",
         [](Options& o, const auto& v) { o.threads = parseInt("-threads", "a count", v[0], 1, 1024); }},
        {"-intersect", "<method>", 1, false, "exact (default), robust, double-geometric, float-geometric, "
                                             "double-algebraic, float-algebraic",
         [](Options& o, const auto& v) {
             const auto m = intersectionMethodFromName(v[0]);
             if (!m) throw UsageError("-intersect: unknown method '" + v[0] + "'");
             o.method = *m;
         }},
        {"-stats", "", 0, false, "print the time each phase took on stderr",
         [](Options& o, const auto&) { o.stats = true; }},
        {"-help", "", 0, false, "print this help and exit",
         [](Options& o, const auto&) { o.help = true; }},
        {"-version", "", 0, false, "print the versions of raytracer and its libraries and exit",
         [](Options& o, const auto&) { o.version = true; }},
    }};
    return table;
}

bool isInformational(const OptionSpec& s) { return s.name == "-help" || s.name == "-version"; }

}  // namespace

std::vector<NamedOutput> outputsOf(const Options& options) {
    std::vector<NamedOutput> outputs;
    if (options.output) outputs.push_back({"-output", *options.output});
    if (options.depth) outputs.push_back({"-depth", options.depth->path});
    if (options.normals) outputs.push_back({"-normals", *options.normals});
    if (options.rayParameter) outputs.push_back({"-t", *options.rayParameter});
    if (options.diff) outputs.push_back({"-diff", options.diff->path});
    return outputs;
}

Options parseCommandLine(const std::vector<std::string>& args) {
    Options options;
    std::vector<std::string_view> seen;
    for (size_t i = 0; i < args.size();) {
        std::string flag = args[i];
        if (flag == "--help" || flag == "-h") flag = "-help";
        if (flag == "--version") flag = "-version";
        const OptionSpec* spec = nullptr;
        for (const auto& s : optionTable())
            if (s.name == flag) spec = &s;
        if (!spec) {
            if (!flag.empty() && flag[0] == '-') throw UsageError("unknown option '" + args[i] + "'");
            throw UsageError("unexpected argument '" + args[i] + "'");
        }
        for (auto name : seen)
            if (name == spec->name) throw UsageError(flag + " given twice");
        seen.push_back(spec->name);
        if (spec->arity > 0 && i + static_cast<size_t>(spec->arity) >= args.size())
            throw UsageError(flag + " needs " + std::to_string(spec->arity) +
                             (spec->arity == 1 ? " value" : " values"));
        std::vector<std::string> values(args.begin() + static_cast<long>(i) + 1,
                                        args.begin() + static_cast<long>(i) + 1 + spec->arity);
        spec->apply(options, values);
        i += 1 + static_cast<size_t>(spec->arity);
        if (options.help || options.version) return options;
    }
    if (options.input.empty()) throw UsageError("missing -input <scene.txt>");
    if (options.width == 0) throw UsageError("missing -size <width> <height>");
    const std::vector<NamedOutput> outputs = outputsOf(options);
    if (outputs.empty())
        throw UsageError("nothing to write: give -output <image.tga>, -depth <dmin> <dmax> <depth.tga>, "
                         "-normals <normals.tga>, -t <depth.exr> or -diff <reference> <diff.png>");
    for (size_t a = 0; a < outputs.size(); ++a)
        for (size_t b = a + 1; b < outputs.size(); ++b)
            if (outputs[a].path == outputs[b].path)
                throw UsageError(std::string(outputs[a].flag) + " and " + std::string(outputs[b].flag) +
                                 " name the same file '" + outputs[a].path + "'");
    return options;
}

namespace {

// "-flag <values>", as the synopsis and the list of flags show it.
std::string flagWithValues(const OptionSpec& s) {
    std::string text(s.name);
    if (!s.values.empty()) text.append(" ").append(s.values);
    return text;
}

std::string synopsisEntry(const OptionSpec& s) {
    if (s.required) return flagWithValues(s);
    std::string entry = "[";
    entry.append(flagWithValues(s)).append("]");
    return entry;
}

// "usage: raytracer" and every flag but -help and -version, wrapped at 80 columns.
std::string synopsis() {
    const std::string head = "usage: raytracer";
    const std::string indent(head.size(), ' ');
    std::string text = head, line = head;
    for (const auto& s : optionTable()) {
        if (isInformational(s)) continue;
        const std::string entry = synopsisEntry(s);
        if (line.size() + 1 + entry.size() > 80) {
            text += "\n" + indent;
            line = indent;
        }
        text += " " + entry;
        line += " " + entry;
    }
    return text + "\n       raytracer -help | -version\n";
}

}  // namespace

std::string usageText() {
    std::string text = synopsis() + "Renders a 6.837 scene with one ray per pixel. Options, in any order:\n";
    // Descriptions start in one column, two spaces after the longest "-flag <values>".
    size_t column = 0;
    for (const auto& s : optionTable()) column = std::max(column, 2 + flagWithValues(s).size());
    column += 2;
    for (const auto& s : optionTable()) {
        std::string line = "  " + flagWithValues(s);
        line.resize(column, ' ');
        // Word-wrapped to 80 columns, every line in the description column.
        size_t start = 0;
        const std::string_view help = s.help;
        while (start < help.size()) {
            size_t end = help.size();
            if (column + (end - start) > 80) {
                end = help.rfind(' ', start + (80 - column));
                if (end == std::string_view::npos || end <= start) end = help.find(' ', start);
                if (end == std::string_view::npos) end = help.size();
            }
            text += line + std::string(help.substr(start, end - start)) + "\n";
            line.assign(column, ' ');
            start = end + 1;
        }
    }
    return text;
}

}  // namespace rt
