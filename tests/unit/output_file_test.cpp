// OutputFile: a file appears under its name only when commit() says it is complete; until
// then, and after any failure, the target is untouched and no temporary is left behind.
#include <gtest/gtest.h>

#include <sys/mount.h>
#include <sys/wait.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <functional>
#include <random>
#include <thread>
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

// On a file system with O_TMPFILE (the test directory's), the file has no name at all until
// it is committed: nothing could be left behind however the process died.
TEST(OutputFile, NothingIsNamedUntilCommit) {
    TempDir dir;
    const std::string target = dir.file("out.tga");
    OutputFile file(target);
    EXPECT_EQ(file.path(), target);
    EXPECT_EQ(file.temporaryPath().rfind("/proc/self/fd/", 0), 0u) << file.temporaryPath();
    file.write("abc", 3);
    file.write("", 0);
    file.write("defg", 4);
    EXPECT_FALSE(exists(target));
    EXPECT_TRUE(dir.list().empty());
    file.commit();
    EXPECT_EQ(readFile(target), "abcdefg");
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

// A symbolic link at the name is written through, as a shell's '>' does: what it points to
// (here through a relative link, in another directory) is replaced, the link kept.
TEST(OutputFile, CommitThroughASymlinkReplacesWhatItPointsTo) {
    TempDir dir;
    ASSERT_EQ(::mkdir(dir.file("images").c_str(), 0755), 0);
    const std::string target = dir.file("out.tga");
    const std::string pointee = dir.file("images/pointee.tga");
    writeFile(pointee, "old");
    ASSERT_EQ(::symlink("images/pointee.tga", target.c_str()), 0);
    OutputFile file(target);
    file.write("new", 3);
    file.commit();
    struct stat st {};
    ASSERT_EQ(::lstat(target.c_str(), &st), 0);
    EXPECT_TRUE(S_ISLNK(st.st_mode));
    EXPECT_EQ(readFile(pointee), "new");
    EXPECT_EQ(dir.list(), (std::vector<std::string>{"images", "out.tga"}));
    EXPECT_EQ(TempDir::listDir(dir.file("images")), std::vector<std::string>{"pointee.tga"});
}

// A link to nothing yet: the file it names is created.
TEST(OutputFile, CommitThroughADanglingSymlinkCreatesItsTarget) {
    TempDir dir;
    ASSERT_EQ(::symlink("made.tga", dir.file("out.tga").c_str()), 0);
    OutputFile file(dir.file("out.tga"));
    file.write("new", 3);
    file.commit();
    EXPECT_EQ(readFile(dir.file("made.tga")), "new");
    EXPECT_EQ(dir.list(), (std::vector<std::string>{"made.tga", "out.tga"}));
}

TEST(OutputFile, NamedPipeOrDeviceIsRefused) {
    TempDir dir;
    ASSERT_EQ(::mkfifo(dir.file("pipe.tga").c_str(), 0644), 0);
    EXPECT_EQ(messageOf([&] { OutputFile file(dir.file("pipe.tga")); }),
              "cannot write '" + dir.file("pipe.tga") + "': it is a named pipe, not a regular file");
    EXPECT_EQ(messageOf([&] { OutputFile file("/dev/null"); }),
              "cannot write '/dev/null': it is a device, not a regular file");
    EXPECT_EQ(dir.list(), std::vector<std::string>{"pipe.tga"});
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

TEST(OutputFile, ADirectoryIsRefused) {
    TempDir dir;
    const std::string target = dir.file("taken");
    ASSERT_EQ(::mkdir(target.c_str(), 0755), 0);
    EXPECT_EQ(messageOf([&] { OutputFile file(target); }), "cannot write '" + target + "': Is a directory");
    EXPECT_EQ(dir.list(), std::vector<std::string>{"taken"});
}

// A directory that appears at the name during the render: the commit fails and cleans up.
TEST(OutputFile, CommitOntoADirectoryFailsAndCleansUp) {
    TempDir dir;
    const std::string target = dir.file("taken");
    {
        OutputFile file(target);
        file.write("x", 1);
        ASSERT_EQ(::mkdir(target.c_str(), 0755), 0);
        ASSERT_EQ(::mkdir((target + "/inside").c_str(), 0755), 0);
        EXPECT_EQ(messageOf([&] { file.commit(); }), "cannot write '" + target + "': Is a directory");
    }
    EXPECT_EQ(dir.list(), std::vector<std::string>{"taken"});
}

// Both or neither: when the second file cannot be put in place, the first, already put in
// place, gets its old content back (an old file), or is removed (a new one).
TEST(OutputFile, CommitTogetherUndoesTheFirstWhenTheSecondFails) {
    for (const bool firstExisted : {true, false}) {
        TempDir dir;
        const std::string first = dir.file("out.tga");
        const std::string second = dir.file("depth.tga");
        if (firstExisted) writeFile(first, "old colour");
        {
            OutputFile a(first);
            OutputFile b(second);
            a.write("new colour", 10);
            b.write("new depth", 9);
            ASSERT_EQ(::mkdir(second.c_str(), 0755), 0);
            ASSERT_EQ(::mkdir((second + "/inside").c_str(), 0755), 0);
            EXPECT_EQ(messageOf([&] { OutputFile::commitTogether({&a, &b}); }),
                      "cannot write '" + second + "': Is a directory");
        }
        if (firstExisted) {
            EXPECT_EQ(readFile(first), "old colour");
            EXPECT_EQ(dir.list(), (std::vector<std::string>{"depth.tga", "out.tga"}));
        } else {
            EXPECT_EQ(dir.list(), std::vector<std::string>{"depth.tga"});
        }
    }
}

TEST(OutputFile, CommitTogetherPutsEveryFileInPlace) {
    TempDir dir;
    writeFile(dir.file("out.tga"), "old colour");
    OutputFile a(dir.file("out.tga"));
    OutputFile b(dir.file("depth.tga"));
    a.write("new colour", 10);
    b.write("new depth", 9);
    OutputFile::commitTogether({&a, &b});
    EXPECT_EQ(readFile(dir.file("out.tga")), "new colour");
    EXPECT_EQ(readFile(dir.file("depth.tga")), "new depth");
    EXPECT_EQ(dir.list(), (std::vector<std::string>{"depth.tga", "out.tga"}));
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
        EXPECT_TRUE(dir.list().empty());  // unnamed until committed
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

// A signal at any moment of a commit of two files: when the process is gone, both files are
// old or both new, and nothing else is there (commitTogether holds fatal signals back while
// it puts the files in place). Many runs, the signal sent after a random delay, so that some
// land inside the commit.
TEST(OutputFile, SignalDuringCommitTogetherLeavesBothOldOrBothNew) {
    std::mt19937 random(12345);
    int bothNew = 0, bothOld = 0;
    for (int run = 0; run < 300; ++run) {
        TempDir dir;
        writeFile(dir.file("out.tga"), "old");
        writeFile(dir.file("depth.tga"), "old");
        const int delayMicroseconds = static_cast<int>(random() % 300);
        const pid_t child = ::fork();
        ASSERT_GE(child, 0) << std::strerror(errno);
        if (child == 0) {
            // The killer waits 0-300 us from when both threads are running; the commit starts
            // 150 us after that: about half the signals come before it, half during or after.
            std::atomic<bool> ready{false};
            std::thread killer([&] {
                ready.store(true);
                std::this_thread::sleep_for(std::chrono::microseconds(delayMicroseconds));
                ::kill(::getpid(), SIGTERM);
            });
            killer.detach();
            while (!ready.load()) {
            }
            const auto start = std::chrono::steady_clock::now();
            OutputFile a(dir.file("out.tga"));
            OutputFile b(dir.file("depth.tga"));
            a.write("new", 3);
            b.write("new", 3);
            while (std::chrono::steady_clock::now() - start < std::chrono::microseconds(150)) {
            }
            OutputFile::commitTogether({&a, &b});
            for (;;) ::pause();  // the signal ends the process
        }
        int status = 0;
        ASSERT_EQ(::waitpid(child, &status, 0), child);
        ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
        const std::string colour = readFile(dir.file("out.tga")), depth = readFile(dir.file("depth.tga"));
        ASSERT_EQ(colour, depth) << "run " << run << ", signal after " << delayMicroseconds << " us";
        ASSERT_EQ(dir.list(), (std::vector<std::string>{"depth.tga", "out.tga"})) << "run " << run;
        (colour == "new" ? bothNew : bothOld)++;
    }
    // Both outcomes happened, so the signals did land on either side of the commit.
    EXPECT_GT(bothNew, 0);
    EXPECT_GT(bothOld, 0);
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
