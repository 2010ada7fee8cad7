// diffImages and describeDiff (image_diff.h): what -diff counts, reports and draws.
#include <gtest/gtest.h>

#include "raytracer/image_diff.h"

namespace rt {
namespace {

Image filled(int w, int h, uint8_t r, uint8_t g, uint8_t b) {
    Image image(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            image.row(y)[3 * x] = r;
            image.row(y)[3 * x + 1] = g;
            image.row(y)[3 * x + 2] = b;
        }
    return image;
}

bool isGrey(const uint8_t* p) { return p[0] == p[1] && p[1] == p[2]; }

TEST(ImageDiff, IdenticalImages) {
    const Image a = filled(5, 3, 200, 10, 30);
    const ImageDiff diff = diffImages(a, filled(5, 3, 200, 10, 30));
    EXPECT_EQ(diff.pixels, 15);
    EXPECT_EQ(diff.differingPixels, 0);
    EXPECT_EQ(diff.largestDifference, 0);
    EXPECT_EQ(describeDiff(diff), "diff: 0 of 15 pixels differ, largest difference 0 (of 255)\n");
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            const uint8_t* p = diff.picture.row(y) + 3 * x;
            EXPECT_TRUE(isGrey(p));
            EXPECT_EQ(p[0], 24 + 240 / 12);  // dimmed: a quarter of the mean, lifted off black
        }
}

TEST(ImageDiff, CountsPixelsAndTheLargestChannelDifference) {
    const Image rendered = filled(4, 4, 100, 100, 100);
    Image reference = filled(4, 4, 100, 100, 100);
    reference.row(0)[0] = 101;                  // (0, 0): 1 in red
    reference.row(1)[3 * 2 + 1] = 93;           // (2, 1): 7 in green
    reference.row(3)[3 * 3] = 0;                // (3, 3): 100 in red and 50 in blue
    reference.row(3)[3 * 3 + 2] = 150;
    const ImageDiff diff = diffImages(rendered, reference);
    EXPECT_EQ(diff.differingPixels, 3);
    EXPECT_EQ(diff.largestDifference, 100);
    EXPECT_EQ(describeDiff(diff), "diff: 3 of 16 pixels differ, largest difference 100 (of 255)\n");
    EXPECT_EQ(diff.picture.row(0)[0], differenceColour(1)[0]);
    const auto seven = differenceColour(7), hundred = differenceColour(100);
    EXPECT_EQ(std::vector<uint8_t>(diff.picture.row(1) + 6, diff.picture.row(1) + 9),
              std::vector<uint8_t>(seven.begin(), seven.end()));
    EXPECT_EQ(std::vector<uint8_t>(diff.picture.row(3) + 9, diff.picture.row(3) + 12),
              std::vector<uint8_t>(hundred.begin(), hundred.end()));
    EXPECT_TRUE(isGrey(diff.picture.row(0) + 3));
}

TEST(ImageDiff, ColourRampRunsFromBlueToRed) {
    EXPECT_EQ(differenceColour(1), (std::array<uint8_t, 3>{0, 80, 255}));
    EXPECT_EQ(differenceColour(255), (std::array<uint8_t, 3>{255, 0, 0}));
    // Never grey, so a difference cannot pass for an unchanged pixel.
    for (int d = 1; d <= 255; ++d) {
        const auto c = differenceColour(d);
        EXPECT_FALSE(c[0] == c[1] && c[1] == c[2]) << d;
    }
    // Red grows and blue shrinks with the difference.
    for (int d = 2; d <= 255; ++d) {
        EXPECT_GE(differenceColour(d)[0], differenceColour(d - 1)[0]) << d;
        EXPECT_LE(differenceColour(d)[2], differenceColour(d - 1)[2]) << d;
    }
}

TEST(ImageDiff, RefusesImagesOfDifferentSizes) {
    EXPECT_THROW(diffImages(Image(2, 3), Image(3, 2)), std::logic_error);
}

}  // namespace
}  // namespace rt
