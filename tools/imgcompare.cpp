// imgcompare: how two images differ, through OpenImageIO.
//
//   imgcompare [--expect N] [--diff diff.png] a.tga b.tga
//
// Prints "differing_pixels=N max_channel_error=E pixels=P" (E in 8-bit steps) and exits 0 if
// exactly N pixels differ (default 0), 1 if another number do, 2 if an image cannot be read
// or the sizes differ. --diff writes an image of |a - b| scaled to be visible.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
    long expected = 0;
    std::string diffPath;
    std::string paths[2];
    int nPaths = 0;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--expect" && i + 1 < argc) {
            expected = std::strtol(argv[++i], nullptr, 10);
        } else if (arg == "--diff" && i + 1 < argc) {
            diffPath = argv[++i];
        } else if (nPaths < 2 && !arg.empty() && arg[0] != '-') {
            paths[nPaths++] = arg;
        } else {
            std::fprintf(stderr, "usage: imgcompare [--expect N] [--diff diff.png] a.tga b.tga\n");
            return 2;
        }
    }
    if (nPaths != 2) {
        std::fprintf(stderr, "usage: imgcompare [--expect N] [--diff diff.png] a.tga b.tga\n");
        return 2;
    }
    OIIO::ImageBuf a(paths[0]), b(paths[1]);
    for (OIIO::ImageBuf* img : {&a, &b}) {
        if (!img->read(0, 0, true, OIIO::TypeDesc::UINT8)) {
            std::fprintf(stderr, "imgcompare: cannot read '%s': %s\n", img->name().c_str(),
                         img->geterror().c_str());
            return 2;
        }
    }
    if (a.spec().width != b.spec().width || a.spec().height != b.spec().height ||
        a.spec().nchannels != b.spec().nchannels) {
        std::fprintf(stderr, "imgcompare: '%s' is %dx%dx%d but '%s' is %dx%dx%d\n",
                     paths[0].c_str(), a.spec().width, a.spec().height, a.spec().nchannels,
                     paths[1].c_str(), b.spec().width, b.spec().height, b.spec().nchannels);
        return 2;
    }
    // Any difference at all fails a pixel: 8-bit channels differ by at least 1/255.
    const auto result = OIIO::ImageBufAlgo::compare(a, b, 0.5f / 255.0f, 0.5f / 255.0f);
    const long differing = static_cast<long>(result.nfail);
    const long maxError = std::lround(result.maxerror * 255.0);
    std::printf("differing_pixels=%ld max_channel_error=%ld pixels=%ld\n", differing, maxError,
                static_cast<long>(a.spec().width) * a.spec().height);
    if (!diffPath.empty() && differing > 0) {
        OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(a, b);
        diff = OIIO::ImageBufAlgo::mul(diff, 64.0f);
        diff.write(diffPath);
        std::printf("diff image: %s\n", diffPath.c_str());
    }
    return differing == expected ? 0 : 1;
}
