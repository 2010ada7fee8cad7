// raytracer: parse the command line, render, write; map every failure to one line on stderr
// and an exit code (2: bad usage, 1: bad input or file system, 3: a bug of ours).
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <new>
#include <string_view>
#include <utility>
#include <vector>
#include <thread>
#include <malloc.h>
#include <sys/stat.h>
#include <unistd.h>

#include "raytracer/command_line.h"
#include "raytracer/diagnostics.h"
#include "raytracer/executable_folder.h"
#include "raytracer/float_image_output.h"
#include "raytracer/image_diff.h"
#include "raytracer/image_output.h"
#include "raytracer/output_file.h"
#include "raytracer/reference_image.h"
#include "raytracer/renderer.h"
#include "raytracer/scene_parser.h"
#include "raytracer/standard_output.h"
#include "raytracer/version.h"

namespace {

using Clock = std::chrono::steady_clock;

double millisecondsSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Refuses, before allocating, images that cannot fit in this machine's memory.
void checkImagesFitInMemory(const rt::Options& options) {
    // Bytes per pixel: 3 for each 8-bit image (colour, depth, normals), 4 for -t's floats; -diff holds the reference
    // and the picture, and renders the colour image even without -output.
    const unsigned long long perPixel = (options.output || options.diff ? 3 : 0) + (options.depth ? 3 : 0) + (options.normals ? 3 : 0) +
                                        (options.rayParameter ? 4 : 0) + (options.diff ? 6 : 0);
    const unsigned long long bytes = static_cast<unsigned long long>(options.width) * options.height * perPixel;
    const long pages = ::sysconf(_SC_PHYS_PAGES);
    const long pageSize = ::sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || pageSize <= 0) return;
    const unsigned long long memory = static_cast<unsigned long long>(pages) * pageSize;
    if (bytes > memory / 2)
        throw rt::InputError("a " + std::to_string(options.width) + "x" +
                             std::to_string(options.height) + " render needs " +
                             std::to_string(bytes >> 20) + " MiB for its images, more than half of " +
                             "this machine's " + std::to_string(memory >> 20) + " MiB of memory");
}

// The same file under two names (the scene as an output, say) would be destroyed by the run.
void checkOutputsAreNotTheInput(const rt::Options& options) {
    struct stat input {};
    if (::stat(options.input.c_str(), &input) != 0) return;  // loadScene will say why
    auto same = [&](const std::string& path) {
        struct stat st {};
        return ::stat(path.c_str(), &st) == 0 && st.st_dev == input.st_dev && st.st_ino == input.st_ino;
    };
    const std::vector<rt::NamedOutput> outputs = rt::outputsOf(options);
    for (const rt::NamedOutput& out : outputs)
        if (same(out.path)) throw rt::cannotWrite(out.path, "it is the input scene '" + options.input + "'");
    auto sameFile = [](const std::string& p, const std::string& q) {
        struct stat a {}, b {};
        return ::stat(p.c_str(), &a) == 0 && ::stat(q.c_str(), &b) == 0 && a.st_dev == b.st_dev &&
               a.st_ino == b.st_ino;
    };
    for (size_t a = 0; a < outputs.size(); ++a)
        for (size_t b = a + 1; b < outputs.size(); ++b)
            if (sameFile(outputs[a].path, outputs[b].path))
                throw rt::UsageError(std::string(outputs[a].flag) + " '" + outputs[a].path + "' and " +
                                     std::string(outputs[b].flag) + " '" + outputs[b].path + "' are the same file");
    if (options.diff)
        for (const rt::NamedOutput& out : outputs)
            if (out.path == options.diff->reference || sameFile(out.path, options.diff->reference))
                throw rt::cannotWrite(out.path, "it is the reference image '" + options.diff->reference + "'");
}

// One thread per core, but no more than one per 256x256 pixels: a thread can take
// milliseconds to get a CPU of its own on a virtual machine (renderer.cpp), and a 200x200
// render measured faster on one thread (bench/README.md). (hardware_concurrency reads sysfs:
// not worth it when the answer is one anyway.)
int defaultThreadCount(long long pixels) {
    const long long forPixels = pixels >> 16;
    if (forPixels <= 1) return 1;
    return static_cast<int>(std::min<long long>(forPixels, std::max(1u, std::thread::hardware_concurrency())));
}

#ifdef RAYTRACER_MODULE_RENDERER_NAME
// Whether a run reads or writes an image through the OpenImageIO module: an image named other
// than .tga, -t's floats, -diff's reference.
bool needsImageModule(const rt::Options& options) {
    if (options.rayParameter || options.diff) return true;
    for (const rt::NamedOutput& out : rt::outputsOf(options))
        if (rt::lowerExtensionOf(out.path) != ".tga") return true;
    return false;
}

// This renderer is linked statically (CMakeLists.txt), and a static executable cannot load the
// module: the same program linked dynamically takes the run over, with the same arguments,
// from beside the module (the build tree) or from <prefix>/lib/raytracer/ (installed). Nothing
// has been read or written yet.
[[noreturn]] void runModuleRenderer(char** argv) {
    const std::string folder = rt::executableFolder();
    const std::string beside = folder + RAYTRACER_MODULE_RENDERER_NAME;
    const std::string installed =
        folder + RAYTRACER_MODULE_RENDERER_INSTALL_DIR "/" RAYTRACER_MODULE_RENDERER_NAME;
    const std::string& path = ::access(beside.c_str(), X_OK) == 0 ? beside : installed;
    ::execv(path.c_str(), argv);
    throw rt::InputError("formats other than TGA need '" + path + "', which could not be run: " +
                         std::strerror(errno));
}
#endif

int run(const std::vector<std::string>& args, [[maybe_unused]] char** argv) {
    const rt::Options options = rt::parseCommandLine(args);
    if (options.help || options.version) {
        rt::finishStandardOutput(options.help ? rt::usageText() : rt::versionText());
        return 0;
    }
#ifdef RAYTRACER_MODULE_RENDERER_NAME
    if (needsImageModule(options)) runModuleRenderer(argv);
#endif
    if (options.previewFlags)
        std::fprintf(stderr, "raytracer: note: -gui, -tessellation and -gouraud drive the course's OpenGL "
                             "preview, which is not part of this program; rendering as usual\n");
    checkImagesFitInMemory(options);
    checkOutputsAreNotTheInput(options);

    // Open the destinations (and read -diff's reference) first: a bad one fails now, not
    // after a long render.
    if (options.diff) rt::checkStandardOutputIsOpen();
    for (const rt::NamedOutput& out : rt::outputsOf(options))
        if (out.flag != std::string_view("-t")) rt::checkImageFitsFormat(out.path, options.width, options.height);
    std::optional<rt::ImageDestination> colorOut, depthOut, normalsOut, diffOut;
    std::optional<rt::FloatImageDestination> rayParameterOut;
    if (options.output) colorOut.emplace(*options.output);
    if (options.depth) depthOut.emplace(options.depth->path);
    if (options.normals) normalsOut.emplace(*options.normals);
    if (options.rayParameter) rayParameterOut.emplace(*options.rayParameter);
    if (options.diff) diffOut.emplace(options.diff->path);
    // Every image this run writes, to be put in place together. Two spellings of one file
    // ("a.tga", "./a.tga", "sub/../a.tga", an absolute path, a link) are one target: compared
    // by directory and name, since the file need not exist yet.
    std::vector<std::pair<std::string, rt::OutputFile*>> files;
    if (colorOut) files.emplace_back("-output '" + *options.output + "'", &colorOut->file());
    if (depthOut) files.emplace_back("-depth '" + options.depth->path + "'", &depthOut->file());
    if (normalsOut) files.emplace_back("-normals '" + *options.normals + "'", &normalsOut->file());
    if (rayParameterOut) files.emplace_back("-t '" + *options.rayParameter + "'", &rayParameterOut->file());
    if (diffOut) files.emplace_back("-diff '" + options.diff->path + "'", &diffOut->file());
    for (size_t a = 0; a < files.size(); ++a)
        for (size_t b = a + 1; b < files.size(); ++b)
            if (files[a].second->target() == files[b].second->target())
                throw rt::UsageError(files[a].first + " and " + files[b].first + " are the same file");
    const rt::Image reference =
        options.diff ? rt::readReferenceImage(options.diff->reference, options.width, options.height) : rt::Image();

    auto start = Clock::now();
    rt::Scene scene = rt::loadScene(options.input);
    const double parseMs = millisecondsSince(start);
    scene.camera->setArithmetic(rt::arithmeticOf(options.method));

    start = Clock::now();
    scene.root->prepare(scene.camera->generateRay(rt::pixelSample(0, 0, options.width, options.height)).context());
    const double buildMs = millisecondsSince(start);

    rt::RenderSettings settings;
    settings.width = options.width;
    settings.height = options.height;
    settings.color = options.output || options.diff;
    settings.rayParameter = options.rayParameter.has_value();
    if (options.depth) settings.depth = rt::DepthRange{options.depth->dmin, options.depth->dmax};
    settings.normals = options.normals.has_value();
    settings.shadeBack = options.shadeBack;
    settings.specularFix = options.specularFix;
    const long long pixels = static_cast<long long>(options.width) * options.height;
    settings.threads = options.threads > 0 ? options.threads : defaultThreadCount(pixels);
    settings.progress = ::isatty(STDERR_FILENO) && pixels >= (1LL << 22);
    // TGA images go to their files as their rows are done, never held whole; other formats,
    // and a colour image -diff compares, are encoded whole at the end.
    rt::ImageSinks sinks;
    if (colorOut && !options.diff) sinks.color = colorOut->rowSink(options.width, options.height);
    if (depthOut) sinks.depth = depthOut->rowSink(options.width, options.height);
    if (normalsOut) sinks.normals = normalsOut->rowSink(options.width, options.height);
    start = Clock::now();
    const rt::RenderedImages images = rt::render(scene, settings, sinks);
    const double renderMs = millisecondsSince(start);

    // Write them all (what was not written as it was rendered), then put them all in place: a
    // failure leaves every old file as it was.
    start = Clock::now();
    if (colorOut) colorOut->write(images.color);
    if (depthOut) depthOut->write(images.depth);
    if (normalsOut) normalsOut->write(images.normals);
    if (rayParameterOut) rayParameterOut->write(images.rayParameter, "Z");
    std::optional<rt::ImageDiff> diff;
    if (diffOut) {
        diff = rt::diffImages(images.color, reference);
        diffOut->write(diff->picture);
    }
    std::vector<rt::OutputFile*> targets;
    for (const auto& [name, file] : files) targets.push_back(file);
    rt::OutputFile::commitTogether(targets);
    const double writeMs = millisecondsSince(start);

    if (options.stats)
        std::fprintf(stderr,
                     "stats: parse_ms=%.3f build_ms=%.3f render_ms=%.3f write_ms=%.3f rays=%lld "
                     "spheres=%zu threads=%d method=%s\n",
                     parseMs, buildMs, renderMs, writeMs,
                     static_cast<long long>(options.width) * options.height, scene.sphereCount(),
                     settings.threads, std::string(rt::intersectionMethodName(options.method)).c_str());
    if (diff) rt::finishStandardOutput(rt::describeDiff(*diff));
    return 0;
}

// Prints one line: control characters in a file name or an argument (a newline, say) are
// shown escaped, as in scene tokens, so the message stays one line.
void printError(const char* prefix, const std::string& message, const char* suffix = "") {
    const std::string line = std::string(prefix) + rt::escapeControlCharacters(message) + suffix + "\n";
    std::fwrite(line.data(), 1, line.size(), stderr);
}

}  // namespace

int main(int argc, char** argv) {
    // Blocks of 1 MiB and more are mapped and go back to the system when freed: glibc would
    // otherwise raise that threshold to the largest block freed so far (the scene's text),
    // and the tens of megabytes a large scene's preparation frees would stay resident.
    mallopt(M_MMAP_THRESHOLD, 1 << 20);
    std::vector<std::string> args(argv + 1, argv + argc);
    try {
        return run(args, argv);
    } catch (const rt::UsageError& e) {
        printError("raytracer: error: ", e.what(), " (see 'raytracer -help')");
        return 2;
    } catch (const rt::ParseError& e) {
        printError("raytracer: ", e.what());
        return 1;
    } catch (const rt::InputError& e) {
        printError("raytracer: error: ", e.what());
        return 1;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "raytracer: error: out of memory\n");
        return 1;
    } catch (const std::exception& e) {
        printError("raytracer: internal error: ", e.what());
        return 3;
    }
}
