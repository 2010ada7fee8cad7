// parseCommandLine: the course's command lines, flags in any order, help, and every usage
// error with its whole message.
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <string>
#include <vector>

#include "raytracer/command_line.h"
#include "raytracer/diagnostics.h"
#include "raytracer/exact.h"

namespace rt {
namespace {

using Args = std::vector<std::string>;

// The UsageError message for args, or "(accepted)".
std::string errorOf(const Args& args) {
    try {
        parseCommandLine(args);
    } catch (const UsageError& e) {
        return e.what();
    }
    return "(accepted)";
}

TEST(CommandLine, ParsesTheCourseCommandLine) {
    const Options o = parseCommandLine({"-input", "scene1_01.txt", "-size", "200", "200", "-output",
                                        "output1_01.tga", "-depth", "9", "10", "depth1_01.tga"});
    EXPECT_FALSE(o.help);
    EXPECT_EQ(o.input, "scene1_01.txt");
    EXPECT_EQ(o.width, 200);
    EXPECT_EQ(o.height, 200);
    ASSERT_TRUE(o.output.has_value());
    EXPECT_EQ(*o.output, "output1_01.tga");
    ASSERT_TRUE(o.depth.has_value());
    EXPECT_EQ(o.depth->dmin.value, 9.0);
    EXPECT_EQ(o.depth->dmax.value, 10.0);
    EXPECT_EQ(o.depth->path, "depth1_01.tga");
    EXPECT_EQ(o.threads, 0);
    EXPECT_EQ(o.method, IntersectionMethod::Exact);
    EXPECT_FALSE(o.stats);
}

TEST(CommandLine, DepthBoundsKeepTheirExactValues) {
    const Options o = parseCommandLine({"-input", "s.txt", "-size", "10", "10", "-depth", "14.5",
                                        "-0.1", "d.tga"});
    ASSERT_TRUE(o.depth.has_value());
    EXPECT_EQ(o.depth->dmin.value, 14.5);
    EXPECT_EQ(exact::toRational(o.depth->dmax), exact::Rational(-1, 10));
    EXPECT_FALSE(o.output.has_value());
}

TEST(CommandLine, FlagsInAnyOrder) {
    const Options o = parseCommandLine({"-depth", "-2", "2", "d.tga", "-threads", "3", "-output",
                                        "o.tga", "-intersect", "robust", "-stats", "-size", "640",
                                        "480", "-input", "scene.txt"});
    EXPECT_EQ(o.input, "scene.txt");
    EXPECT_EQ(o.width, 640);
    EXPECT_EQ(o.height, 480);
    EXPECT_EQ(*o.output, "o.tga");
    EXPECT_EQ(o.depth->dmin.value, -2.0);
    EXPECT_EQ(o.depth->dmax.value, 2.0);
    EXPECT_EQ(o.depth->path, "d.tga");
    EXPECT_EQ(o.threads, 3);
    EXPECT_EQ(o.method, IntersectionMethod::Robust);
    EXPECT_TRUE(o.stats);
}

TEST(CommandLine, OnlyAnOutputOrOnlyADepth) {
    const Options colour = parseCommandLine({"-input", "s.txt", "-size", "1", "65535", "-output", "o.tga"});
    EXPECT_EQ(colour.width, 1);
    EXPECT_EQ(colour.height, 65535);
    EXPECT_TRUE(colour.output.has_value());
    EXPECT_FALSE(colour.depth.has_value());
}

TEST(CommandLine, EveryIntersectionMethodByName) {
    const std::pair<const char*, IntersectionMethod> methods[] = {
        {"exact", IntersectionMethod::Exact},
        {"robust", IntersectionMethod::Robust},
        {"double-geometric", IntersectionMethod::DoubleGeometric},
        {"float-geometric", IntersectionMethod::FloatGeometric},
        {"double-algebraic", IntersectionMethod::DoubleAlgebraic},
        {"float-algebraic", IntersectionMethod::FloatAlgebraic},
    };
    for (const auto& [name, method] : methods) {
        const Options o = parseCommandLine({"-input", "s.txt", "-size", "2", "2", "-output", "o.tga",
                                            "-intersect", name});
        EXPECT_EQ(o.method, method) << name;
        EXPECT_EQ(intersectionMethodName(method), name);
        EXPECT_EQ(intersectionMethodFromName(name), method);
    }
    EXPECT_EQ(intersectionMethodFromName("Exact"), std::nullopt);
}

TEST(CommandLine, Help) {
    for (const char* flag : {"-help", "--help", "-h"}) {
        const Options o = parseCommandLine({flag});
        EXPECT_TRUE(o.help) << flag;
    }
    // Help wins over whatever is missing, and stops the parse before later errors.
    EXPECT_TRUE(parseCommandLine({"-input", "s.txt", "-help"}).help);
    EXPECT_TRUE(parseCommandLine({"--help", "-bogus", "-size", "0", "0"}).help);
}

// The lines of text, without their newlines.
std::vector<std::string> linesOf(const std::string& text) {
    std::vector<std::string> lines;
    size_t start = 0;
    for (size_t nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1)
        lines.push_back(text.substr(start, nl - start));
    return lines;
}

const char* const kEveryFlag[] = {"-input", "-size", "-output", "-depth", "-t", "-diff", "-normals",
                                  "-shade_back", "-specular_fix", "-gui", "-tessellation", "-gouraud",
                                  "-threads", "-intersect", "-stats", "-help", "-version"};

TEST(CommandLine, UsageSynopsisNamesEveryFlag) {
    const std::string text = usageText();
    EXPECT_EQ(text.rfind("usage: raytracer -input <scene.txt> -size <width> <height> [-output <image.tga>]\n", 0), 0u)
        << text;
    // The synopsis is everything before the line that starts the list of flags.
    const std::string synopsis = text.substr(0, text.find("Renders a"));
    for (const std::string flag : {"[-depth <dmin> <dmax> <depth.tga>]", "[-t <depth.exr>]",
                                   "[-diff <reference> <diff.png>]", "[-threads <n>]",
                                   "[-intersect <method>]", "[-stats]", "raytracer -help | -version"})
        EXPECT_NE(synopsis.find(flag), std::string::npos) << flag << " not in\n" << synopsis;
}

TEST(CommandLine, UsageListsEveryFlagWithItsDescriptionInOneColumn) {
    const std::vector<std::string> lines = linesOf(usageText());
    const auto first = std::find_if(lines.begin(), lines.end(),
                                    [](const std::string& l) { return l.rfind("  -", 0) == 0; });
    ASSERT_NE(first, lines.end());
    // The description starts after the widest "-flag <values>" and two spaces.
    const size_t column = first->find_first_not_of(' ', first->find("  ", 2));
    std::vector<std::string> listed;
    for (auto line = first; line != lines.end(); ++line) {
        EXPECT_LE(line->size(), 80u) << *line;
        ASSERT_GT(line->size(), column) << *line;
        EXPECT_NE((*line)[column], ' ') << "description not in column " << column << ": " << *line;
        EXPECT_EQ((*line)[column - 1], ' ') << *line;
        if (line->rfind("  -", 0) == 0) listed.push_back(line->substr(2, line->find(' ', 2) - 2));
        else EXPECT_EQ(line->find_first_not_of(' '), column) << "continuation line: " << *line;
    }
    EXPECT_EQ(listed, std::vector<std::string>(std::begin(kEveryFlag), std::end(kEveryFlag)));
    EXPECT_NE(usageText().find("float-algebraic"), std::string::npos);
}

TEST(CommandLine, Version) {
    // Like -help, -version wins over whatever is missing and stops the parse.
    EXPECT_TRUE(parseCommandLine({"-version"}).version);
    EXPECT_TRUE(parseCommandLine({"--version"}).version);
    EXPECT_TRUE(parseCommandLine({"-input", "s.txt", "-version", "-bogus"}).version);
}

const Args kGood = {"-input", "s.txt", "-size", "200", "200", "-output", "o.tga"};

Args with(Args args, const Args& more) {
    args.insert(args.end(), more.begin(), more.end());
    return args;
}

TEST(CommandLineError, UnknownFlag) {
    EXPECT_EQ(errorOf(with(kGood, {"-bogus"})), "unknown option '-bogus'");
    EXPECT_EQ(errorOf({"--input", "s.txt"}), "unknown option '--input'");
    EXPECT_EQ(errorOf({"-Input", "s.txt"}), "unknown option '-Input'");
    EXPECT_EQ(errorOf({"-"}), "unknown option '-'");
}

TEST(CommandLineError, StrayArgument) {
    EXPECT_EQ(errorOf(with(kGood, {"extra.txt"})), "unexpected argument 'extra.txt'");
    EXPECT_EQ(errorOf({"scene.txt"}), "unexpected argument 'scene.txt'");
    EXPECT_EQ(errorOf({""}), "unexpected argument ''");
}

TEST(CommandLineError, MissingValues) {
    EXPECT_EQ(errorOf({"-input"}), "-input needs 1 value");
    EXPECT_EQ(errorOf({"-input", "s.txt", "-size", "200"}), "-size needs 2 values");
    EXPECT_EQ(errorOf({"-input", "s.txt", "-size"}), "-size needs 2 values");
    EXPECT_EQ(errorOf(with(kGood, {"-depth", "9", "10"})), "-depth needs 3 values");
    EXPECT_EQ(errorOf(with(kGood, {"-output"})), "-output given twice");
    EXPECT_EQ(errorOf({"-input", "s.txt", "-size", "2", "2", "-output"}), "-output needs 1 value");
    EXPECT_EQ(errorOf(with(kGood, {"-threads"})), "-threads needs 1 value");
    EXPECT_EQ(errorOf(with(kGood, {"-intersect"})), "-intersect needs 1 value");
}

// A flag where a value belongs is taken as the value, and refused as a number.
TEST(CommandLineError, FlagWhereAValueBelongs) {
    EXPECT_EQ(errorOf({"-size", "200", "-output", "o.tga"}),
              "-size expects a height from 1 to 65535, got '-output'");
}

TEST(CommandLineError, BadSizes) {
    EXPECT_EQ(errorOf({"-input", "s.txt", "-size", "0", "200", "-output", "o.tga"}),
              "-size expects a width from 1 to 65535, got '0'");
    EXPECT_EQ(errorOf({"-input", "s.txt", "-size", "200", "0", "-output", "o.tga"}),
              "-size expects a height from 1 to 65535, got '0'");
    EXPECT_EQ(errorOf({"-input", "s.txt", "-size", "70000", "200", "-output", "o.tga"}),
              "-size expects a width from 1 to 65535, got '70000'");
    EXPECT_EQ(errorOf({"-input", "s.txt", "-size", "65536", "200", "-output", "o.tga"}),
              "-size expects a width from 1 to 65535, got '65536'");
    EXPECT_EQ(errorOf({"-input", "s.txt", "-size", "abc", "200", "-output", "o.tga"}),
              "-size expects a width from 1 to 65535, got 'abc'");
    EXPECT_EQ(errorOf({"-input", "s.txt", "-size", "200", "-5", "-output", "o.tga"}),
              "-size expects a height from 1 to 65535, got '-5'");
    for (const char* bad : {"+5", "5x", " 5", "5 ", "5.0", "1e2", "", "99999999999999999999"}) {
        EXPECT_EQ(errorOf({"-input", "s.txt", "-size", bad, "200", "-output", "o.tga"}),
                  std::string("-size expects a width from 1 to 65535, got '") + bad + "'");
    }
}

TEST(CommandLineError, BadDepthNumbers) {
    for (const char* bad : {"inf", "nan", "abc", "1e400", "", "0x10", "9,5", "1e101", "-2e100", "1e-101"}) {
        EXPECT_EQ(errorOf(with(kGood, {"-depth", bad, "10", "d.tga"})),
                  std::string("-depth expects decimal numbers of magnitude 1e-100 to 1e100 (or 0), got '") + bad + "'");
        EXPECT_EQ(errorOf(with(kGood, {"-depth", "9", bad, "d.tga"})),
                  std::string("-depth expects decimal numbers of magnitude 1e-100 to 1e100 (or 0), got '") + bad + "'");
    }
    const Options o = parseCommandLine(with(kGood, {"-depth", "0", "1e100", "d.tga"}));
    EXPECT_EQ(o.depth->dmax.value, 1e100);
    EXPECT_EQ(parseCommandLine(with(kGood, {"-depth", "-1e-100", "0", "d.tga"})).depth->dmin.value, -1e-100);
}

TEST(CommandLineError, EmptyFileNames) {
    EXPECT_EQ(errorOf({"-input", "", "-size", "2", "2", "-output", "o.tga"}),
              "-input expects a scene file name, got ''");
    EXPECT_EQ(errorOf({"-input", "s.txt", "-size", "2", "2", "-output", ""}),
              "-output expects an image file name, got ''");
    EXPECT_EQ(errorOf({"-input", "s.txt", "-size", "2", "2", "-depth", "1", "2", ""}),
              "-depth expects an image file name, got ''");
}

TEST(CommandLineError, OutputAndDepthTheSameFile) {
    EXPECT_EQ(errorOf(with(kGood, {"-depth", "1", "2", "o.tga"})),
              "-output and -depth name the same file 'o.tga'");
}

TEST(CommandLineError, EqualDepthBounds) {
    EXPECT_EQ(errorOf(with(kGood, {"-depth", "9", "9", "d.tga"})),
              "-depth needs dmin different from dmax, got 9 and 9");
    EXPECT_EQ(errorOf(with(kGood, {"-depth", "9", "9.000", "d.tga"})),
              "-depth needs dmin different from dmax, got 9 and 9.000");
    EXPECT_EQ(errorOf(with(kGood, {"-depth", "0", "-0", "d.tga"})),
              "-depth needs dmin different from dmax, got 0 and -0");
}

TEST(CommandLine, DepthBoundsThatOneDoubleHoldsAreStillDifferent) {
    // 1 and 1.00000000000000001 round to the same double, but they are different decimals:
    // the depth bytes between them are well defined (and decided exactly).
    const Options o = parseCommandLine(with(kGood, {"-depth", "1", "1.00000000000000001", "d.tga"}));
    ASSERT_TRUE(o.depth);
    EXPECT_EQ(o.depth->dmin.value, o.depth->dmax.value);
}

TEST(CommandLineError, NothingToWrite) {
    EXPECT_EQ(errorOf({"-input", "s.txt", "-size", "200", "200"}),
              "nothing to write: give -output <image.tga>, -depth <dmin> <dmax> <depth.tga>, "
              "-normals <normals.tga>, -t <depth.exr> or -diff <reference> <diff.png>");
}

TEST(CommandLine, RayParameterAloneIsSomethingToWrite) {
    const Options o = parseCommandLine({"-input", "s.txt", "-size", "2", "2", "-t", "t.exr"});
    ASSERT_TRUE(o.rayParameter.has_value());
    EXPECT_EQ(*o.rayParameter, "t.exr");
    EXPECT_FALSE(o.output.has_value());
}

TEST(CommandLine, DiffTakesAReferenceAndAnImage) {
    const Options o = parseCommandLine({"-input", "s.txt", "-size", "2", "2", "-diff", "ref.tga", "d.png"});
    ASSERT_TRUE(o.diff.has_value());
    EXPECT_EQ(o.diff->reference, "ref.tga");
    EXPECT_EQ(o.diff->path, "d.png");
    EXPECT_EQ(errorOf({"-input", "s.txt", "-size", "2", "2", "-diff", "ref.tga"}), "-diff needs 2 values");
    EXPECT_EQ(errorOf({"-input", "s.txt", "-size", "2", "2", "-diff", "", "d.png"}),
              "-diff expects a reference image name, got ''");
}

TEST(CommandLineError, RayParameterInAnEightBitFormat) {
    for (const char* name : {"t.tga", "dir/T.TGA", "x.Tga"})
        EXPECT_EQ(errorOf(with(kGood, {"-t", name})),
                  std::string("-t writes 32-bit floats, which a .tga cannot hold: use .exr, got '") + name + "'");
    EXPECT_EQ(errorOf(with(kGood, {"-t", ""})), "-t expects an image file name, got ''");
    EXPECT_EQ(parseCommandLine(with(kGood, {"-t", "tga.d/t.exr"})).rayParameter, "tga.d/t.exr");
}

TEST(CommandLineError, AnyTwoOutputsTheSameFile) {
    EXPECT_EQ(errorOf(with(kGood, {"-t", "o.tga.exr", "-diff", "r.tga", "o.tga.exr"})),
              "-t and -diff name the same file 'o.tga.exr'");
    EXPECT_EQ(errorOf(with(kGood, {"-diff", "r.tga", "o.tga"})), "-output and -diff name the same file 'o.tga'");
    EXPECT_EQ(errorOf(with(kGood, {"-depth", "1", "2", "d.exr", "-t", "d.exr"})),
              "-depth and -t name the same file 'd.exr'");
}

TEST(CommandLineError, MissingInputOrSize) {
    EXPECT_EQ(errorOf({"-size", "200", "200", "-output", "o.tga"}), "missing -input <scene.txt>");
    EXPECT_EQ(errorOf({"-input", "s.txt", "-output", "o.tga"}), "missing -size <width> <height>");
    EXPECT_EQ(errorOf({}), "missing -input <scene.txt>");
}

TEST(CommandLineError, DuplicateFlag) {
    EXPECT_EQ(errorOf(with(kGood, {"-input", "t.txt"})), "-input given twice");
    EXPECT_EQ(errorOf(with(kGood, {"-size", "10", "10"})), "-size given twice");
    EXPECT_EQ(errorOf(with(kGood, {"-stats", "-stats"})), "-stats given twice");
    EXPECT_EQ(errorOf(with(kGood, {"-threads", "2", "-threads", "2"})), "-threads given twice");
    EXPECT_EQ(errorOf(with(kGood, {"-depth", "1", "2", "a.tga", "-depth", "1", "2", "b.tga"})),
              "-depth given twice");
}

TEST(CommandLineError, BadIntersectionMethod) {
    EXPECT_EQ(errorOf(with(kGood, {"-intersect", "fast"})), "-intersect: unknown method 'fast'");
    EXPECT_EQ(errorOf(with(kGood, {"-intersect", "EXACT"})), "-intersect: unknown method 'EXACT'");
    EXPECT_EQ(errorOf(with(kGood, {"-intersect", ""})), "-intersect: unknown method ''");
}

TEST(CommandLineError, BadThreads) {
    for (const char* bad : {"0", "-1", "1025", "abc", "2.5", ""}) {
        EXPECT_EQ(errorOf(with(kGood, {"-threads", bad})),
                  std::string("-threads expects a count from 1 to 1024, got '") + bad + "'");
    }
    EXPECT_EQ(parseCommandLine(with(kGood, {"-threads", "1024"})).threads, 1024);
    EXPECT_EQ(parseCommandLine(with(kGood, {"-threads", "1"})).threads, 1);
}

}  // namespace
}  // namespace rt

namespace rt {
namespace {

TEST(CommandLineAssignment3, PreviewFlagsAreAcceptedAndSpecularFixParsed) {
    const Options o = parseCommandLine({"-input", "s.txt", "-size", "300", "300", "-output", "o.tga", "-gui",
                                        "-tessellation", "100", "50", "-gouraud", "-specular_fix"});
    EXPECT_TRUE(o.previewFlags);
    EXPECT_TRUE(o.specularFix);
    const Options plain = parseCommandLine({"-input", "s.txt", "-size", "3", "3", "-output", "o.tga"});
    EXPECT_FALSE(plain.previewFlags);
    EXPECT_FALSE(plain.specularFix);
}

}  // namespace
}  // namespace rt
