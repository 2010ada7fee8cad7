// writeTga: the exact bytes of small images (header, B-G-R order, top row first), the
// chunked path for larger ones, and the sizes a TGA header cannot state.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "raytracer/diagnostics.h"
#include "raytracer/image.h"
#include "raytracer/image_output.h"
#include "raytracer/output_file.h"
#include "raytracer/tga_writer.h"
#include "test_temp_dir.h"

namespace rt {
namespace {

using testing::readFile;
using testing::TempDir;

std::string header(int width, int height) {
    std::string h(18, '\0');
    h[2] = 2;  // uncompressed true-colour
    h[12] = static_cast<char>(width & 0xff);
    h[13] = static_cast<char>(width >> 8);
    h[14] = static_cast<char>(height & 0xff);
    h[15] = static_cast<char>(height >> 8);
    h[16] = 24;
    h[17] = 0x20;  // top-left origin
    return h;
}

std::string writtenBytes(const Image& image, const TempDir& dir) {
    const std::string path = dir.file("out.tga");
    OutputFile file(path);
    writeTga(image, file);
    file.commit();
    return readFile(path);
}

void setPixel(Image& image, int x, int y, uint8_t r, uint8_t g, uint8_t b) {
    uint8_t* p = image.row(y) + 3 * x;
    p[0] = r;
    p[1] = g;
    p[2] = b;
}

TEST(TgaWriter, ExactBytesOfATwoByThreeImage) {
    Image image(3, 2);  // rows from the top
    setPixel(image, 0, 0, 255, 0, 0);     // top left red
    setPixel(image, 1, 0, 0, 255, 0);     // green
    setPixel(image, 2, 0, 0, 0, 255);     // blue
    setPixel(image, 0, 1, 1, 2, 3);       // bottom row
    setPixel(image, 1, 1, 0x10, 0x20, 0x30);
    setPixel(image, 2, 1, 250, 251, 252);
    TempDir dir;
    const std::string expected = header(3, 2) +
                                 std::string("\x00\x00\xff" "\x00\xff\x00" "\xff\x00\x00", 9) +
                                 std::string("\x03\x02\x01" "\x30\x20\x10" "\xfc\xfb\xfa", 9);
    EXPECT_EQ(writtenBytes(image, dir), expected);
}

TEST(TgaWriter, OnePixel) {
    Image image(1, 1);
    setPixel(image, 0, 0, 25, 51, 255);
    TempDir dir;
    EXPECT_EQ(writtenBytes(image, dir), header(1, 1) + std::string("\xff\x33\x19", 3));
}

TEST(TgaWriter, HeaderStatesSizesLittleEndian) {
    Image image(300, 2);
    TempDir dir;
    const std::string bytes = writtenBytes(image, dir);
    ASSERT_EQ(bytes.size(), 18u + 300 * 2 * 3);
    EXPECT_EQ(bytes.substr(0, 18), header(300, 2));
    EXPECT_EQ(static_cast<unsigned char>(bytes[12]), 0x2c);
    EXPECT_EQ(static_cast<unsigned char>(bytes[13]), 0x01);
}

// Larger than the writer's 32 KiB buffer: every row still lands in its place.
TEST(TgaWriter, ImageLargerThanOneChunk) {
    const int w = 1000, h = 700;
    Image image(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            setPixel(image, x, y, static_cast<uint8_t>(x), static_cast<uint8_t>(y), static_cast<uint8_t>(x + y));
    TempDir dir;
    const std::string bytes = writtenBytes(image, dir);
    ASSERT_EQ(bytes.size(), 18u + static_cast<size_t>(w) * h * 3);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; x += 37) {
            const size_t at = 18 + (static_cast<size_t>(y) * w + x) * 3;
            ASSERT_EQ(static_cast<uint8_t>(bytes[at]), static_cast<uint8_t>(x + y)) << x << ", " << y;
            ASSERT_EQ(static_cast<uint8_t>(bytes[at + 1]), static_cast<uint8_t>(y)) << x << ", " << y;
            ASSERT_EQ(static_cast<uint8_t>(bytes[at + 2]), static_cast<uint8_t>(x)) << x << ", " << y;
        }
    }
}

// The writer swaps red and blue sixteen bytes at a time with a scalar tail: every width from
// 1 to 23 pixels puts every byte of every pixel in its place.
TEST(TgaWriter, EveryByteOfEveryNarrowWidth) {
    TempDir dir;
    for (int w = 1; w <= 23; ++w) {
        const int h = 3;
        Image image(w, h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                setPixel(image, x, y, static_cast<uint8_t>(3 * x + 1), static_cast<uint8_t>(100 + y),
                         static_cast<uint8_t>(200 - x));
        const std::string bytes = writtenBytes(image, dir);
        ASSERT_EQ(bytes.size(), 18u + static_cast<size_t>(w) * h * 3);
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                const size_t at = 18 + (static_cast<size_t>(y) * w + x) * 3;
                EXPECT_EQ(static_cast<uint8_t>(bytes[at]), static_cast<uint8_t>(200 - x)) << w << ": " << x << ", " << y;
                EXPECT_EQ(static_cast<uint8_t>(bytes[at + 1]), static_cast<uint8_t>(100 + y)) << w << ": " << x << ", " << y;
                EXPECT_EQ(static_cast<uint8_t>(bytes[at + 2]), static_cast<uint8_t>(3 * x + 1)) << w << ": " << x << ", " << y;
            }
        }
    }
}

TEST(TgaWriter, LargestWidthAHeaderStates) {
    Image image(kMaxTgaDimension, 1);
    setPixel(image, kMaxTgaDimension - 1, 0, 7, 8, 9);
    TempDir dir;
    const std::string bytes = writtenBytes(image, dir);
    ASSERT_EQ(bytes.size(), 18u + 65535u * 3);
    EXPECT_EQ(bytes.substr(0, 18), header(65535, 1));
    EXPECT_EQ(bytes.substr(bytes.size() - 3), std::string("\x09\x08\x07", 3));
}

TEST(TgaWriter, RefusesSizesAHeaderCannotState) {
    TempDir dir;
    for (const auto& [w, h] : {std::pair{0, 0}, std::pair{0, 5}, std::pair{65536, 1}, std::pair{1, 65536}}) {
        OutputFile file(dir.file("bad.tga"));
        try {
            writeTga(Image(w, h), file);
            ADD_FAILURE() << w << "x" << h << " written";
        } catch (const std::invalid_argument& e) {
            EXPECT_STREQ(e.what(), "a TGA image is 1 to 65535 pixels wide and high");
        }
    }
    EXPECT_TRUE(dir.list().empty());  // no temporary left behind
}

TEST(ImageDestination, WritesTgaByExtensionCaseInsensitively) {
    TempDir dir;
    Image image(1, 1);
    setPixel(image, 0, 0, 1, 2, 3);
    ImageDestination out(dir.file("OUT.TGA"));
    out.write(image);
    out.commit();
    EXPECT_EQ(readFile(dir.file("OUT.TGA")), header(1, 1) + std::string("\x03\x02\x01", 3));
}

TEST(ImageDestination, RefusesANameWithoutExtension) {
    TempDir dir;
    try {
        ImageDestination out(dir.file("out"));
        ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "cannot write '" + dir.file("out") +
                                             "': no file extension to choose an image format by (use .tga)");
    }
    EXPECT_TRUE(dir.list().empty());
}

}  // namespace
}  // namespace rt
