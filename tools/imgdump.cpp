// imgdump: an image's layout and every pixel value, through OpenImageIO, for tests to check.
//
//   imgdump image.exr
//
// Prints "width=W height=H channels=C format=F names=N1,N2,..." (F as OpenImageIO names the
// file's own pixel type: float, half, uint8, ...), then one line per pixel, rows from the top,
// each value as a C99 hexadecimal float (exact: "0x1.2p+3", "inf") of the value read as a
// 32-bit float (8-bit channels read as byte / 255). Exits 2 if the image cannot be read.
#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: imgdump image\n");
        return 2;
    }
    auto in = OIIO::ImageInput::open(argv[1]);
    if (!in) {
        std::fprintf(stderr, "imgdump: cannot read '%s': %s\n", argv[1], OIIO::geterror().c_str());
        return 2;
    }
    const OIIO::ImageSpec& spec = in->spec();
    std::string names;
    for (const auto& name : spec.channelnames) names += (names.empty() ? "" : ",") + name;
    std::printf("width=%d height=%d channels=%d format=%s names=%s\n", spec.width, spec.height, spec.nchannels,
                spec.format.c_str(), names.c_str());
    std::vector<float> values(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, values.data())) {
        std::fprintf(stderr, "imgdump: cannot read '%s': %s\n", argv[1], in->geterror().c_str());
        return 2;
    }
    for (size_t p = 0; p < values.size(); p += static_cast<size_t>(spec.nchannels)) {
        for (int c = 0; c < spec.nchannels; ++c)
            std::printf(c ? " %a" : "%a", static_cast<double>(values[p + static_cast<size_t>(c)]));
        std::printf("\n");
    }
    return 0;
}
