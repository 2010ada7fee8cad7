// raytracer: parse the command line, render, write; map every failure to one line on stderr
// and an exit code (2: bad usage, 1: bad input or file system, 3: a bug of ours).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <new>
#include <thread>
#include <sys/stat.h>
#include <unistd.h>

#include "raytracer/command_line.h"
#include "raytracer/diagnostics.h"
#include "raytracer/image_output.h"
#include "raytracer/renderer.h"
#include "raytracer/scene_parser.h"

namespace {

using Clock = std::chrono::steady_clock;

double millisecondsSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

rt::UsageError sameOutputs(const rt::Options& options) {
    return rt::UsageError("-output '" + *options.output + "' and -depth '" + options.depth->path +
                          "' are the same file");
}

// Refuses, before allocating, images that cannot fit in this machine's memory.
void checkImagesFitInMemory(const rt::Options& options) {
    const unsigned long long images = (options.output ? 1 : 0) + (options.depth ? 1 : 0);
    const unsigned long long bytes =
        static_cast<unsigned long long>(options.width) * options.height * 3 * images;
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
    struct stat input {}, color {}, depth {};
    const bool haveInput = ::stat(options.input.c_str(), &input) == 0;  // else loadScene says why
    const bool haveColor = options.output && ::stat(options.output->c_str(), &color) == 0;
    const bool haveDepth = options.depth && ::stat(options.depth->path.c_str(), &depth) == 0;
    auto same = [](const struct stat& a, const struct stat& b) { return a.st_dev == b.st_dev && a.st_ino == b.st_ino; };
    if (haveInput && haveColor && same(color, input))
        throw rt::cannotWrite(*options.output, "it is the input scene '" + options.input + "'");
    if (haveInput && haveDepth && same(depth, input))
        throw rt::cannotWrite(options.depth->path, "it is the input scene '" + options.input + "'");
    if (haveColor && haveDepth && same(color, depth)) throw sameOutputs(options);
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

int run(const std::vector<std::string>& args) {
    const rt::Options options = rt::parseCommandLine(args);
    if (options.help) {
        // stdio, not iostream: initialising iostreams costs every run a few dozen page faults.
        const std::string usage = rt::usageText();
        if (std::fwrite(usage.data(), 1, usage.size(), stdout) != usage.size() || std::fflush(stdout) != 0)
            return 1;
        return 0;
    }
    checkImagesFitInMemory(options);
    checkOutputsAreNotTheInput(options);

    // Open the destinations first: a bad one fails now, not after a long render.
    if (options.output) rt::checkImageFitsFormat(*options.output, options.width, options.height);
    if (options.depth) rt::checkImageFitsFormat(options.depth->path, options.width, options.height);
    std::optional<rt::ImageDestination> colorOut, depthOut;
    if (options.output) colorOut.emplace(*options.output);
    if (options.depth) depthOut.emplace(options.depth->path);
    // Two spellings of one file ("a.tga", "./a.tga", "sub/../a.tga", an absolute path, a
    // link): compared by directory and name, since the file need not exist yet.
    if (colorOut && depthOut && colorOut->file().target() == depthOut->file().target())
        throw sameOutputs(options);

    auto start = Clock::now();
    rt::Scene scene = rt::loadScene(options.input);
    const double parseMs = millisecondsSince(start);
    scene.camera->setIntersectionMethod(options.method);

    start = Clock::now();
    scene.root->prepare(scene.camera->generateRay(rt::pixelSample(0, 0, options.width, options.height)).context());
    const double buildMs = millisecondsSince(start);

    rt::RenderSettings settings;
    settings.width = options.width;
    settings.height = options.height;
    settings.color = options.output.has_value();
    if (options.depth) settings.depth = rt::DepthRange{options.depth->dmin, options.depth->dmax};
    const long long pixels = static_cast<long long>(options.width) * options.height;
    settings.threads = options.threads > 0 ? options.threads : defaultThreadCount(pixels);
    settings.progress = ::isatty(STDERR_FILENO) && pixels >= (1LL << 22);
    start = Clock::now();
    const rt::RenderedImages images = rt::render(scene, settings);
    const double renderMs = millisecondsSince(start);

    // Write both, then put both in place: a failure leaves every old file as it was.
    start = Clock::now();
    if (colorOut) colorOut->write(images.color);
    if (depthOut) depthOut->write(images.depth);
    std::vector<rt::OutputFile*> files;
    if (colorOut) files.push_back(&colorOut->file());
    if (depthOut) files.push_back(&depthOut->file());
    rt::OutputFile::commitTogether(files);
    const double writeMs = millisecondsSince(start);

    if (options.stats)
        std::fprintf(stderr,
                     "stats: parse_ms=%.3f build_ms=%.3f render_ms=%.3f write_ms=%.3f rays=%lld "
                     "spheres=%zu threads=%d method=%s\n",
                     parseMs, buildMs, renderMs, writeMs,
                     static_cast<long long>(options.width) * options.height, scene.spheres.size(),
                     settings.threads, std::string(rt::intersectionMethodName(options.method)).c_str());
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
    std::vector<std::string> args(argv + 1, argv + argc);
    try {
        return run(args);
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
