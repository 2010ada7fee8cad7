// MappedTextFile: the text of a file as readTextFile gives it, and a file cut short while it is
// mapped is an error, not a crash (SIGBUS).
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <unistd.h>

#include "raytracer/diagnostics.h"
#include "raytracer/scene_parser.h"
#include "raytracer/text_file.h"
#include "test_temp_dir.h"

namespace rt {
namespace {

void write(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

TEST(MappedTextFile, GivesWhatReadTextFileReads) {
    testing::TempDir dir;
    for (const std::string& text : {std::string(), std::string("a"), std::string(4096, 'x'), std::string(10000, '\n') + "end",
                                   std::string(MappedTextFile::kCopiedBelow, 'y')}) {
        write(dir.file("t.txt"), text);
        const MappedTextFile file(dir.file("t.txt"), "scene");
        EXPECT_EQ(file.text(), readTextFile(dir.file("t.txt"), "scene"));
        EXPECT_NO_THROW(file.checkUnchanged());
    }
}

TEST(MappedTextFile, RefusesWhatReadTextFileRefuses) {
    testing::TempDir dir;
    try {
        MappedTextFile(dir.path(), "scene");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "cannot read scene '" + dir.path() + "': it is a directory");
    }
    try {
        MappedTextFile(dir.file("none.txt"), "scene");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "cannot open scene '" + dir.file("none.txt") + "': No such file or directory");
    }
}

TEST(MappedTextFile, AFileTruncatedWhileMappedReadsAsZerosAndIsReported) {
    testing::TempDir dir;
    const std::string path = dir.file("t.txt");
    const size_t size = MappedTextFile::kCopiedBelow + 3 * 4096;  // large enough to be mapped
    write(path, std::string(size, 'x'));
    const MappedTextFile file(path, "scene");
    ASSERT_EQ(::truncate(path.c_str(), 0), 0);
    // The pages are gone from the file: reading them faults, and the handler gives zeros.
    const std::string_view text = file.text();
    EXPECT_EQ(text[5000], '\0');
    EXPECT_EQ(text[size - 1], '\0');
    try {
        file.checkUnchanged();
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "cannot read scene '" + path + "': it was truncated while it was read");
    }
}

// A small file is read, not mapped: cutting it short afterwards changes nothing of its text.
TEST(MappedTextFile, ASmallFileIsCopiedAndKeepsItsTextWhenTruncated) {
    testing::TempDir dir;
    const std::string path = dir.file("t.txt");
    const std::string whole = std::string(MappedTextFile::kCopiedBelow - 1, 'x');
    write(path, whole);
    const MappedTextFile file(path, "scene");
    ASSERT_EQ(::truncate(path.c_str(), 0), 0);
    EXPECT_EQ(file.text(), whole);
    EXPECT_NO_THROW(file.checkUnchanged());
}

}  // namespace
}  // namespace rt
