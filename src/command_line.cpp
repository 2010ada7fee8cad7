#include "raytracer/command_line.h"

#include <array>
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

struct OptionSpec {
    std::string_view name;
    int arity;
    std::string_view help;
    std::function<void(Options&, const std::vector<std::string>&)> apply;
};

const std::array<OptionSpec, 8>& optionTable() {
    static const std::array<OptionSpec, 8> table{{
        {"-input", 1, "<scene.txt>          the scene to render (required)",
         [](Options& o, const auto& v) { o.input = fileName("-input", "a scene file name", v[0]); }},
        {"-size", 2, "<width> <height>      image size in pixels, 1 to 65535 (required)",
         [](Options& o, const auto& v) {
             o.width = parseInt("-size", "a width", v[0], 1, kMaxTgaDimension);
             o.height = parseInt("-size", "a height", v[1], 1, kMaxTgaDimension);
         }},
        {"-output", 1, "<image.tga>         the colour image (.tga; other extensions via OpenImageIO)",
         [](Options& o, const auto& v) { o.output = fileName("-output", "an image file name", v[0]); }},
        {"-depth", 3, "<dmin> <dmax> <image.tga>  the depth image: white at dmin, black at dmax",
         [](Options& o, const auto& v) {
             DepthOutput d{parseNumber("-depth", v[0]), parseNumber("-depth", v[1]),
                           fileName("-depth", "an image file name", v[2])};
             // Compared as the decimals they are: 1 and 1.00000000000000001 are one double.
             if (exact::toRational(d.dmin) == exact::toRational(d.dmax))
                 throw UsageError("-depth needs dmin different from dmax, got " + v[0] + " and " + v[1]);
             o.depth = d;
         }},
        {"-threads", 1, "<n>                  render threads, 1 to 1024 (default: one per core, one per 65536 pixels at most)",
         [](Options& o, const auto& v) { o.threads = parseInt("-threads", "a count", v[0], 1, 1024); }},
        {"-intersect", 1, "<method>           exact (default), robust, double-geometric,\n"
                          "                                 float-geometric, double-algebraic, float-algebraic",
         [](Options& o, const auto& v) {
             const auto m = intersectionMethodFromName(v[0]);
             if (!m) throw UsageError("-intersect: unknown method '" + v[0] + "'");
             o.method = *m;
         }},
        {"-stats", 0, "                     print phase timings to stderr",
         [](Options& o, const auto&) { o.stats = true; }},
        {"-help", 0, "                      print this help and exit",
         [](Options& o, const auto&) { o.help = true; }},
    }};
    return table;
}

}  // namespace

Options parseCommandLine(const std::vector<std::string>& args) {
    Options options;
    std::vector<std::string_view> seen;
    for (size_t i = 0; i < args.size();) {
        std::string flag = args[i];
        if (flag == "--help" || flag == "-h") flag = "-help";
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
        if (options.help) return options;
    }
    if (options.input.empty()) throw UsageError("missing -input <scene.txt>");
    if (options.width == 0) throw UsageError("missing -size <width> <height>");
    if (options.output && options.depth && *options.output == options.depth->path)
        throw UsageError("-output and -depth name the same file '" + *options.output + "'");
    if (!options.output && !options.depth)
        throw UsageError("nothing to write: give -output <image.tga>, -depth <dmin> <dmax> <image.tga>, or both");
    return options;
}

std::string usageText() {
    std::string text =
        "usage: raytracer -input <scene.txt> -size <width> <height> [-output <image.tga>]\n"
        "                 [-depth <dmin> <dmax> <depth.tga>] [-threads <n>] [-intersect <method>]\n"
        "Renders a 6.837 scene with one ray per pixel. Options, in any order:\n";
    for (const auto& s : optionTable()) text += "  " + std::string(s.name) + " " + std::string(s.help) + "\n";
    return text;
}

}  // namespace rt
