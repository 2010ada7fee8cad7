// Fuzz target: bytes split on NUL into arguments -> rt::parseCommandLine.
//
// The contract under test: either Options that satisfy every documented constraint, or
// rt::UsageError with a one-line message. Any other exception or a crash is a finding.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "raytracer/command_line.h"
#include "raytracer/diagnostics.h"
#include "raytracer/exact.h"
#include "raytracer/tga_writer.h"

namespace {

[[noreturn]] void finding(const std::string& what) {
    std::fprintf(stderr, "FINDING (fuzz_command_line): %s\n", what.c_str());
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    // "a\0b\0" is {"a", "b"}; a trailing NUL ends the last argument, "a\0\0b" has an empty one.
    std::vector<std::string> args;
    std::string current;
    for (size_t i = 0; i < size; ++i) {
        if (data[i] == 0) {
            args.push_back(current);
            current.clear();
        } else {
            current.push_back(static_cast<char>(data[i]));
        }
    }
    if (!current.empty()) args.push_back(current);

    rt::Options options;
    try {
        options = rt::parseCommandLine(args);
    } catch (const rt::UsageError& e) {
        const std::string message = e.what();
        if (message.empty()) finding("UsageError with an empty message");
        // The message quotes arguments as given; what must hold is that it is one line
        // unless an argument itself contained a line break.
        bool argumentHasNewline = false;
        for (const auto& a : args) argumentHasNewline |= a.find('\n') != std::string::npos;
        if (!argumentHasNewline && message.find('\n') != std::string::npos)
            finding("UsageError message spans lines: " + message);
        return 0;
    } catch (const std::exception& e) {
        finding(std::string("parseCommandLine threw something other than rt::UsageError: ") + e.what());
    } catch (...) {
        finding("parseCommandLine threw a non-std exception");
    }
    if (options.help || options.version) return 0;
    if (options.input.empty()) finding("accepted without -input");
    if (options.width < 1 || options.width > rt::kMaxTgaDimension || options.height < 1 ||
        options.height > rt::kMaxTgaDimension)
        finding("accepted a size out of range");
    const auto outputs = rt::outputsOf(options);
    if (outputs.empty()) finding("accepted with nothing to write");
    for (size_t a = 0; a < outputs.size(); ++a)
        for (size_t b = a + 1; b < outputs.size(); ++b)
            if (outputs[a].path == outputs[b].path) finding("accepted two outputs to one file");
    if (options.depth) {
        if (!std::isfinite(options.depth->dmin.value) || !std::isfinite(options.depth->dmax.value))
            finding("accepted a non-finite depth range");
        // Compared as the decimals they are: two decimals one double holds are a valid range.
        if (rt::exact::toRational(options.depth->dmin) == rt::exact::toRational(options.depth->dmax))
            finding("accepted dmin == dmax");
    }
    if (options.threads < 0 || options.threads > 1024) finding("accepted a thread count out of range");
    return 0;
}
