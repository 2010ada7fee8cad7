// resolveOutputTarget: where an output name leads, whatever its spelling, and what may not be
// replaced.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <string>

#include "raytracer/diagnostics.h"
#include "raytracer/output_target.h"
#include "test_temp_dir.h"

namespace rt {
namespace {

using testing::TempDir;
using testing::writeFile;

std::string refusal(const std::string& path) {
    try {
        resolveOutputTarget(path);
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(OutputTarget, SpellingsOfOneFileThatDoesNotExistYetAreEqual) {
    TempDir dir;
    ASSERT_EQ(::mkdir(dir.file("sub").c_str(), 0755), 0);
    const OutputTarget plain = resolveOutputTarget(dir.file("a.tga"));
    EXPECT_FALSE(plain.exists);
    EXPECT_EQ(plain.name, "a.tga");
    EXPECT_TRUE(plain == resolveOutputTarget(dir.path() + "/./a.tga"));
    EXPECT_TRUE(plain == resolveOutputTarget(dir.path() + "/sub/../a.tga"));
    EXPECT_TRUE(plain == resolveOutputTarget(dir.path() + "//a.tga"));
    EXPECT_FALSE(plain == resolveOutputTarget(dir.file("b.tga")));
    EXPECT_FALSE(plain == resolveOutputTarget(dir.file("sub/a.tga")));
}

TEST(OutputTarget, ASymlinkLeadsToWhatItNames) {
    TempDir dir;
    ASSERT_EQ(::mkdir(dir.file("images").c_str(), 0755), 0);
    writeFile(dir.file("images/real.tga"), "x");
    ASSERT_EQ(::symlink("images/real.tga", dir.file("link.tga").c_str()), 0);
    ASSERT_EQ(::symlink("link.tga", dir.file("link2.tga").c_str()), 0);  // a chain of two
    const OutputTarget target = resolveOutputTarget(dir.file("link2.tga"));
    EXPECT_TRUE(target.exists);
    EXPECT_EQ(target.name, "real.tga");
    EXPECT_TRUE(target == resolveOutputTarget(dir.file("images/real.tga")));
}

TEST(OutputTarget, WhatMayNotBeReplacedIsRefused) {
    TempDir dir;
    ASSERT_EQ(::mkdir(dir.file("d.tga").c_str(), 0755), 0);
    ASSERT_EQ(::symlink("loop.tga", dir.file("loop.tga").c_str()), 0);
    EXPECT_EQ(refusal(dir.file("d.tga")), "cannot write '" + dir.file("d.tga") + "': Is a directory");
    EXPECT_EQ(refusal("/dev/null"), "cannot write '/dev/null': it is a device, not a regular file");
    EXPECT_EQ(refusal(dir.file("loop.tga")),
              "cannot write '" + dir.file("loop.tga") + "': Too many levels of symbolic links");
    EXPECT_EQ(refusal(dir.file("none/a.tga")),
              "cannot write '" + dir.file("none/a.tga") + "': No such file or directory");
    EXPECT_EQ(refusal(""), "cannot write '': not a file name");
}

}  // namespace
}  // namespace rt
