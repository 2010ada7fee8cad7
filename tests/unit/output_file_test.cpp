// OutputFile: a file appears under its name only when commit() says it is complete; until
// then, and after any failure, the target is untouched and no temporary is left behind.
#include <gtest/gtest.h>

#include <sys/mount.h>
#include <sys/wait.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "raytracer/diagnostics.h"
#include "raytracer/output_file.h"
#include "test_temp_dir.h"

namespace rt {
namespace {

using testing::exists;
using testing::readFile;
using testing::TempDir;
using testing::writeFile;

std::string messageOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(OutputFile, NothingAppearsAtTheTargetUntilCommit) {
    TempDir dir;
    const std::string target = dir.file("out.tga");
    OutputFile file(target);
    EXPECT_EQ(file.path(), target);
    // The temporary: hidden, beside the target.
    const std::string prefix = dir.path() + "/.out.tga.";
    EXPECT_EQ(file.temporaryPath().rfind(prefix, 0), 0u) << file.temporaryPath();
    EXPECT_EQ(file.temporaryPath().size(), prefix.size() + 6);
    EXPECT_TRUE(exists(file.temporaryPath()));
    file.write("abc", 3);
    file.write("", 0);
    file.write("defg", 4);
    EXPECT_FALSE(exists(target));
    EXPECT_EQ(dir.list().size(), 1u);
    file.commit();
    EXPECT_EQ(readFile(target), "abcdefg");
    EXPECT_FALSE(exists(file.temporaryPath()));
    EXPECT_EQ(dir.list(), std::vector<std::string>{"out.tga"});
}

TEST(OutputFile, DestructorWithoutCommitLeavesNoTrace) {
    TempDir dir;
    {
        OutputFile file(dir.file("out.tga"));
        file.write("partial", 7);
    }
    EXPECT_TRUE(dir.list().empty());
}

TEST(OutputFile, DestructorWithoutCommitKeepsAnExistingTarget) {
    TempDir dir;
    const std::string target = dir.file("out.tga");
    writeFile(target, "the good old image");
    {
        OutputFile file(target);
        file.write("new", 3);
        EXPECT_EQ(readFile(target), "the good old image");
    }
    EXPECT_EQ(readFile(target), "the good old image");
    EXPECT_EQ(dir.list(), std::vector<std::string>{"out.tga"});
}

TEST(OutputFile, CommitReplacesAnExistingTarget) {
    TempDir dir;
    const std::string target = dir.file("out.tga");
    writeFile(target, "old old old old");
    OutputFile file(target);
    file.write("new", 3);
    file.commit();
    EXPECT_EQ(readFile(target), "new");
    EXPECT_EQ(dir.list(), std::vector<std::string>{"out.tga"});
}

// An existing file is replaced by exchanging names (output_file.cpp says why): another hard
// link to the old file keeps the old content, as with rename(), and nothing is left over.
TEST(OutputFile, CommitOverAHardLinkedTargetLeavesTheOtherLinkAlone) {
    TempDir dir;
    const std::string target = dir.file("out.tga");
    const std::string other = dir.file("other.tga");
    writeFile(target, "old");
    ASSERT_EQ(::link(target.c_str(), other.c_str()), 0);
    OutputFile file(target);
    file.write("new", 3);
    file.commit();
    EXPECT_EQ(readFile(target), "new");
    EXPECT_EQ(readFile(other), "old");
    EXPECT_EQ(dir.list(), (std::vector<std::string>{"other.tga", "out.tga"}));
}

// A symbolic link as the target is replaced by the image, as rename() does; what it pointed
// to is untouched.
TEST(OutputFile, CommitOverASymlinkReplacesTheLink) {
    TempDir dir;
    const std::string target = dir.file("out.tga");
    const std::string pointee = dir.file("pointee.tga");
    writeFile(pointee, "old");
    ASSERT_EQ(::symlink(pointee.c_str(), target.c_str()), 0);
    OutputFile file(target);
    file.write("new", 3);
    file.commit();
    struct stat st {};
    ASSERT_EQ(::lstat(target.c_str(), &st), 0);
    EXPECT_TRUE(S_ISREG(st.st_mode));
    EXPECT_EQ(readFile(target), "new");
    EXPECT_EQ(readFile(pointee), "old");
    EXPECT_EQ(dir.list(), (std::vector<std::string>{"out.tga", "pointee.tga"}));
}

TEST(OutputFile, SuffixEndsTheTemporaryName) {
    TempDir dir;
    OutputFile file(dir.file("out.png"), ".png");
    const std::string& temp = file.temporaryPath();
    ASSERT_GE(temp.size(), 4u);
    EXPECT_EQ(temp.substr(temp.size() - 4), ".png");
    EXPECT_EQ(temp.rfind(dir.path() + "/.out.png.", 0), 0u);
}

TEST(OutputFile, FileIsReadableAsUsual) {
    TempDir dir;
    const mode_t old = ::umask(022);
    {
        OutputFile file(dir.file("out.tga"));
        file.commit();
    }
    ::umask(old);
    struct stat st {};
    ASSERT_EQ(::stat(dir.file("out.tga").c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0644u);
}

TEST(OutputFile, ExternalWriterThenCommit) {
    TempDir dir;
    OutputFile file(dir.file("out.png"), ".png");
    file.closeForExternalWriter();
    writeFile(file.temporaryPath(), "written by someone else");
    file.commit();
    EXPECT_EQ(readFile(dir.file("out.png")), "written by someone else");
}

TEST(OutputFile, MissingDirectoryThrowsAtConstruction) {
    TempDir dir;
    const std::string target = dir.file("missing/out.tga");
    EXPECT_EQ(messageOf([&] { OutputFile file(target); }),
              "cannot write '" + target + "': No such file or directory");
    EXPECT_TRUE(dir.list().empty());
}

TEST(OutputFile, NotAFileName) {
    EXPECT_EQ(messageOf([] { OutputFile file(""); }), "cannot write '': not a file name");
    TempDir dir;
    EXPECT_EQ(messageOf([&] { OutputFile file(dir.path() + "/"); }),
              "cannot write '" + dir.path() + "/': not a file name");
}

TEST(OutputFile, CommitOntoADirectoryFailsAndCleansUp) {
    TempDir dir;
    const std::string target = dir.file("taken");
    ASSERT_EQ(::mkdir(target.c_str(), 0755), 0);
    ASSERT_EQ(::mkdir((target + "/inside").c_str(), 0755), 0);
    {
        OutputFile file(target);
        file.write("x", 1);
        EXPECT_EQ(messageOf([&] { file.commit(); }), "cannot write '" + target + "': Is a directory");
    }
    EXPECT_EQ(dir.list(), std::vector<std::string>{"taken"});
}

// More files at once than the signal handler's table holds: each still works and cleans up.
TEST(OutputFile, ManyAtOnce) {
    TempDir dir;
    {
        std::vector<std::unique_ptr<OutputFile>> files;
        for (int i = 0; i < 12; ++i) {
            std::string name = "f";  // (not "f" + to_string(i): GCC 12 warns falsely, -Wrestrict)
            name += std::to_string(i);
            name += ".tga";
            files.push_back(std::make_unique<OutputFile>(dir.file(name)));
            files.back()->write("x", 1);
        }
        EXPECT_EQ(dir.list().size(), 12u);
        files[3]->commit();
    }
    EXPECT_EQ(dir.list(), std::vector<std::string>{"f3.tga"});
}

// A run interrupted by SIGINT, SIGTERM or SIGHUP dies of that signal with no temporary left.
TEST(OutputFile, InterruptedRunLeavesNoTemporary) {
    for (int signal : {SIGINT, SIGTERM, SIGHUP}) {
        TempDir dir;
        writeFile(dir.file("out.tga"), "previous");
        const pid_t child = ::fork();
        ASSERT_GE(child, 0) << std::strerror(errno);
        if (child == 0) {
            OutputFile file(dir.file("out.tga"));
            OutputFile other(dir.file("depth.tga"));
            file.write("partial", 7);
            ::raise(signal);
            ::_exit(0);  // not reached: the signal ends the process
        }
        int status = 0;
        ASSERT_EQ(::waitpid(child, &status, 0), child);
        EXPECT_TRUE(WIFSIGNALED(status)) << "signal " << signal << ": status " << status;
        if (WIFSIGNALED(status)) {
            EXPECT_EQ(WTERMSIG(status), signal);
        }
        EXPECT_EQ(dir.list(), std::vector<std::string>{"out.tga"}) << "signal " << signal;
        EXPECT_EQ(readFile(dir.file("out.tga")), "previous");
    }
}

// A tiny tmpfs: the write that does not fit fails with the system's reason, and nothing is
// left on the file system.
class TinyFileSystem {
public:
    TinyFileSystem() {
        if (::geteuid() != 0) {
            m_reason = "needs root to mount a tmpfs";
            return;
        }
        if (::mount("raytracer-unit", m_dir.path().c_str(), "tmpfs", MS_NOSUID | MS_NODEV, "size=64k") != 0) {
            m_reason = std::string("cannot mount a tmpfs: ") + std::strerror(errno);
            return;
        }
        m_mounted = true;
    }
    ~TinyFileSystem() {
        if (m_mounted) ::umount2(m_dir.path().c_str(), MNT_DETACH);
    }
    bool mounted() const { return m_mounted; }
    const std::string& reason() const { return m_reason; }
    const TempDir& dir() const { return m_dir; }

private:
    TempDir m_dir;
    bool m_mounted = false;
    std::string m_reason;
};

TEST(OutputFile, FullDiskFailsTheWriteAndLeavesNothing) {
    TinyFileSystem fs;
    if (!fs.mounted()) GTEST_SKIP() << fs.reason();
    const std::string target = fs.dir().file("out.tga");
    writeFile(target, "previous");
    {
        OutputFile file(target);
        const std::string megabyte(1 << 20, 'x');
        EXPECT_EQ(messageOf([&] { file.write(megabyte.data(), megabyte.size()); }),
                  "cannot write '" + target + "': No space left on device");
    }
    EXPECT_EQ(readFile(target), "previous");
    EXPECT_EQ(TempDir::listDir(fs.dir().path()), std::vector<std::string>{"out.tga"});
}

}  // namespace
}  // namespace rt
