// ImageBands, TgaRowWriter and OutputFile::writeAt: an image streamed band by band reaches its
// sink whole, every row once, in chunks of whole bands, whatever the order and the threads;
// a TGA written that way is byte for byte the one writeTga writes; a failing sink fails the
// render and leaves no file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "raytracer/diagnostics.h"
#include "raytracer/image.h"
#include "raytracer/image_bands.h"
#include "raytracer/image_output.h"
#include "raytracer/output_file.h"
#include "raytracer/renderer.h"
#include "raytracer/scene_parser.h"
#include "raytracer/tga_writer.h"
#include "test_temp_dir.h"

namespace rt {
namespace {

using testing::readFile;
using testing::TempDir;

// Keeps every row it is given, and how they came.
class RecordingSink : public RowSink {
public:
    RecordingSink(int width, int height, size_t room = 0, bool bgr = false)
        : m_width(width), m_room(room), m_bgr(bgr), m_rows(static_cast<size_t>(height)) {}
    size_t headerRoom() const override { return m_room; }
    bool takesBgr() const override { return m_bgr; }
    void takeRows(int y0, int rows, uint8_t* pixels) override {
        const std::lock_guard lock(m_mutex);
        calls.emplace_back(y0, rows);
        if (y0 == 0 && m_room > 0) std::memset(pixels - m_room, 0xab, m_room);  // the room is writable
        const size_t rowBytes = 3 * static_cast<size_t>(m_width);
        for (int k = 0; k < rows; ++k) {
            std::vector<uint8_t>& row = m_rows.at(static_cast<size_t>(y0 + k));
            EXPECT_TRUE(row.empty()) << "row " << y0 + k << " taken twice";
            row.assign(pixels + k * rowBytes, pixels + (k + 1) * rowBytes);
        }
    }
    const std::vector<uint8_t>& row(int y) const { return m_rows.at(static_cast<size_t>(y)); }
    std::vector<std::pair<int, int>> calls;

private:
    int m_width;
    size_t m_room;
    bool m_bgr;
    std::mutex m_mutex;
    std::vector<std::vector<uint8_t>> m_rows;
};

uint8_t pattern(int x, int y, int c) { return static_cast<uint8_t>(x * 7 + y * 13 + c * 101); }

// Fills bands of the image in the given order, as the renderer does, from several threads,
// each pixel's channels in the sink's order.
void fillBands(ImageBands& bands, int width, int height, int bandRows, const std::vector<int>& order, int threads) {
    const int red = bands.redByte();
    const int byteOf[3] = {red, 1, 2 - red};
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) {
        pool.emplace_back([&, t] {
            for (size_t k = static_cast<size_t>(t); k < order.size(); k += static_cast<size_t>(threads)) {
                const int y0 = order[k] * bandRows, y1 = std::min(height, y0 + bandRows);
                uint8_t* p = bands.band(y0, y1);
                for (int y = y0; y < y1; ++y)
                    for (int x = 0; x < width; ++x)
                        for (int c = 0; c < 3; ++c)
                            p[(static_cast<size_t>(y - y0) * width + x) * 3 + byteOf[c]] = pattern(x, y, c);
                bands.bandDone(y0, y1);
            }
        });
    }
    for (std::thread& t : pool) t.join();
}

TEST(ImageBands, ChunksAreWholeBandsOfAboutAQuarterMebibyte) {
    EXPECT_EQ(ImageBands::chunkRowsFor(200, 200, 8), 200);    // a course image: one chunk
    EXPECT_EQ(ImageBands::chunkRowsFor(4096, 4096, 8), 16);   // 192 KiB
    EXPECT_EQ(ImageBands::chunkRowsFor(65535, 10, 8), 8);     // at least one band
    EXPECT_EQ(ImageBands::chunkRowsFor(1000, 700, 8), 80);
    EXPECT_EQ(ImageBands::chunkRowsFor(1, 1, 8), 1);
}

// Every row reaches the sink once, intact, in chunks that start at multiples of the chunk
// size, whatever order the bands are done in and from however many threads.
TEST(ImageBands, EveryRowReachesTheSinkOnceInWholeChunks) {
    const int width = 1000, height = 701, bandRows = 8;
    const int bandCount = (height + bandRows - 1) / bandRows;
    std::mt19937 random(7);
    for (int threads : {1, 2, 5}) {
        std::vector<int> order(static_cast<size_t>(bandCount));
        for (int k = 0; k < bandCount; ++k) order[static_cast<size_t>(k)] = k;
        if (threads > 1) std::shuffle(order.begin(), order.end(), random);
        RecordingSink sink(width, height, 18);
        {
            ImageBands bands(width, height, bandRows, sink);
            fillBands(bands, width, height, bandRows, order, threads);
        }
        const int chunkRows = ImageBands::chunkRowsFor(width, height, bandRows);
        EXPECT_EQ(sink.calls.size(), static_cast<size_t>((height + chunkRows - 1) / chunkRows)) << threads;
        for (const auto& [y0, rows] : sink.calls) {
            EXPECT_EQ(y0 % chunkRows, 0);
            EXPECT_EQ(rows, std::min(chunkRows, height - y0));
        }
        for (int y = 0; y < height; ++y) {
            const std::vector<uint8_t>& row = sink.row(y);
            ASSERT_EQ(row.size(), 3u * width) << "row " << y << ", " << threads << " threads";
            for (int x = 0; x < width; x += 37)
                for (int c = 0; c < 3; ++c) ASSERT_EQ(row[static_cast<size_t>(3 * x + c)], pattern(x, y, c)) << x << ", " << y;
        }
    }
}

// Without a sink the bands are the rows of the image itself.
TEST(ImageBands, WholeImageIsWrittenInPlace) {
    Image image(30, 20);
    ImageBands bands(image);
    fillBands(bands, 30, 20, 8, {2, 0, 1}, 1);
    for (int y = 0; y < 20; ++y)
        for (int x = 0; x < 30; ++x)
            for (int c = 0; c < 3; ++c) ASSERT_EQ(image.row(y)[3 * x + c], pattern(x, y, c));
}

class ThrowingSink : public RowSink {
public:
    void takeRows(int, int, uint8_t*) override { throw InputError("disk full"); }
};

// What the sink throws comes out of bandDone; a band handed out and never finished is freed
// with the rest (the sanitizer build checks that nothing leaks).
TEST(ImageBands, ASinkFailureComesOutOfBandDone) {
    ThrowingSink sink;
    {
        ImageBands bands(100, 40, 8, sink);
        std::memset(bands.band(8, 16), 1, 8 * 300);
    }
    ImageBands bands(100, 8, 8, sink);
    std::memset(bands.band(0, 8), 1, 8 * 300);
    EXPECT_THROW(bands.bandDone(0, 8), InputError);
}

std::string tgaOfWholeImage(const Image& image, const TempDir& dir) {
    const std::string path = dir.file("whole.tga");
    OutputFile file(path);
    writeTga(image, file);
    file.commit();
    return readFile(path);
}

// Streamed through TgaRowWriter (which takes B, G, R), in any order of bands from any threads,
// a TGA is byte for byte the one writeTga writes of the whole image, for narrow and wide
// images, of one chunk and of many.
TEST(TgaRowWriter, StreamedFileIsTheWholeImagesFile) {
    TempDir dir;
    std::mt19937 random(11);
    for (const auto& [width, height] : {std::pair{1, 1}, std::pair{3, 2}, std::pair{7, 9}, std::pair{23, 17},
                                        std::pair{1000, 701}, std::pair{4096, 40}}) {
        Image image(width, height);
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x)
                for (int c = 0; c < 3; ++c) image.row(y)[3 * x + c] = pattern(x, y, c);
        const std::string expected = tgaOfWholeImage(image, dir);
        const int bandCount = (height + 7) / 8;
        std::vector<int> order(static_cast<size_t>(bandCount));
        for (int k = 0; k < bandCount; ++k) order[static_cast<size_t>(k)] = k;
        std::shuffle(order.begin(), order.end(), random);
        const std::string path = dir.file("streamed.tga");
        OutputFile file(path);
        TgaRowWriter rows(file, width, height);
        {
            ImageBands bands(width, height, 8, rows);
            fillBands(bands, width, height, 8, order, 3);
        }
        EXPECT_TRUE(rows.complete());
        file.commit();
        EXPECT_EQ(readFile(path), expected) << width << "x" << height;
    }
}

TEST(TgaRowWriter, RefusesSizesAHeaderCannotState) {
    TempDir dir;
    OutputFile file(dir.file("bad.tga"));
    EXPECT_THROW(TgaRowWriter(file, 0, 5), std::invalid_argument);
    EXPECT_THROW(TgaRowWriter(file, 65536, 1), std::invalid_argument);
}

// Pieces written at their offsets in any order make the file; a piece left out is caught at
// the commit, which then leaves nothing behind.
TEST(OutputFile, PiecesWrittenAtTheirOffsets) {
    TempDir dir;
    {
        OutputFile file(dir.file("out.bin"));
        file.writeAt("ghij", 4, 6);
        file.writeAt("abc", 3, 0);
        file.writeAt("def", 3, 3);
        file.commit();
    }
    EXPECT_EQ(readFile(dir.file("out.bin")), "abcdefghij");
    {
        OutputFile file(dir.file("holed.bin"));
        file.writeAt("abc", 3, 0);
        file.writeAt("ghij", 4, 6);
        try {
            file.commit();
            ADD_FAILURE() << "a file with a hole was committed";
        } catch (const InputError& e) {
            EXPECT_EQ(std::string(e.what()), "cannot write '" + dir.file("holed.bin") +
                                                 "': the file holds 10 of the 7 bytes written");
        }
    }
    EXPECT_EQ(dir.list(), std::vector<std::string>{"out.bin"});
}

// render() with sinks: the streamed images are the ones it returns without them, in the
// sink's channel order, and are left empty in what it returns.
TEST(Render, StreamedImagesAreTheWholeOnes) {
    std::string text = "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 7 }\n"
                       "Materials { numMaterials 2 PhongMaterial { diffuseColor 1 0.5 0 }"
                       " PhongMaterial { diffuseColor 0 1 0.25 } }\nGroup { numObjects 30\n";
    for (int i = 0; i < 30; ++i)
        text += "MaterialIndex " + std::to_string(i % 2) + " Sphere { center " + std::to_string((i * 37) % 11 - 5) + "." +
                std::to_string(i % 10) + " " + std::to_string((i * 53) % 9 - 4) + " " + std::to_string(i % 7 - 3) +
                " radius 0." + std::to_string(3 + i % 7) + " }\n";
    text += "}\n";
    const int width = 300, height = 190;  // 8-row bands, 80-row chunks: the last ones partial
    for (int threads : {1, 3}) {
        for (bool bgr : {false, true}) {
            const bool normals = bgr;
            RenderSettings settings;
            settings.width = width;
            settings.height = height;
            settings.depth = DepthRange{SceneNumber(5.0), SceneNumber(14.0)};
            settings.normals = normals;
            settings.threads = threads;
            Scene whole = parseScene(text, "scene.txt");
            const RenderedImages expected = render(whole, settings);
            RecordingSink color(width, height, 18, bgr), depth(width, height), normal(width, height, 0, bgr);
            Scene streamed = parseScene(text, "scene.txt");
            const RenderedImages images =
                render(streamed, settings, ImageSinks{&color, &depth, normals ? &normal : nullptr});
            EXPECT_EQ(images.color.width(), 0);
            EXPECT_EQ(images.depth.width(), 0);
            EXPECT_EQ(images.normals.width(), 0);
            // The whole image's row y, its pixels' red and blue swapped for a B, G, R sink.
            auto rowOf = [&](const Image& image, int y) {
                std::vector<uint8_t> row(image.row(y), image.row(y) + 3 * width);
                if (bgr)
                    for (size_t x = 0; x < row.size(); x += 3) std::swap(row[x], row[x + 2]);
                return row;
            };
            for (int y = 0; y < height; ++y) {
                ASSERT_EQ(color.row(y), rowOf(expected.color, y)) << y;
                ASSERT_EQ(depth.row(y), std::vector<uint8_t>(expected.depth.row(y), expected.depth.row(y) + 3 * width)) << y;
                if (normals) {
                    ASSERT_EQ(normal.row(y), rowOf(expected.normals, y)) << y;
                }
            }
        }
    }
}

// A sink that fails (a full disk) fails the render with its error, whatever the threads.
TEST(Render, AFailingSinkFailsTheRender) {
    const std::string text = "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 7 }\n"
                             "Materials { numMaterials 1 PhongMaterial { diffuseColor 1 0.5 0 } }\n"
                             "Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 2 } }\n";
    for (int threads : {1, 2, 7}) {
        RenderSettings settings;
        settings.width = 500;
        settings.height = 500;
        settings.threads = threads;
        ThrowingSink sink;
        Scene scene = parseScene(text, "scene.txt");
        EXPECT_THROW(render(scene, settings, ImageSinks{&sink, nullptr, nullptr}), InputError) << threads;
    }
}

}  // namespace
}  // namespace rt
