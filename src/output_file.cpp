#include "raytracer/output_file.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <mutex>
#include <pthread.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/utsname.h>
#include <unistd.h>

#include "raytracer/diagnostics.h"

namespace rt {

namespace {

// ---- Signals ---------------------------------------------------------------------------------
// The named temporaries alive now, for the signal handler, which may only call unlink() and
// read preallocated memory. A render has at most a handful of outputs.
constexpr int kMaxTemporaries = 8;
constexpr size_t kMaxPathLength = 4096;
char g_tempPaths[kMaxTemporaries][kMaxPathLength];
std::atomic<bool> g_tempInUse[kMaxTemporaries];
std::once_flag g_handlersInstalled;
// While files are being put in place, a fatal signal waits (commitTogether).
std::atomic<bool> g_committing{false};
std::atomic<int> g_deferredSignal{0};

// Every signal whose default action ends the process and that can be caught. (SIGKILL
// cannot; unnamed files make it harmless. Crashes, SIGSEGV and the like, are left to the
// sanitizers and the default action.)
constexpr int kFatalSignals[] = {SIGHUP,  SIGINT,    SIGQUIT,   SIGTERM, SIGUSR1, SIGUSR2, SIGALRM,
                                 SIGVTALRM, SIGPROF, SIGXCPU, SIGPIPE, SIGPOLL, SIGPWR};

extern "C" void removeTemporariesAndDie(int signal) {
    if (g_committing.load()) {
        // Another thread is putting files in place: it dies of this signal when done.
        g_deferredSignal.store(signal);
        return;
    }
    for (int i = 0; i < kMaxTemporaries; ++i)
        if (g_tempInUse[i].load()) ::unlink(g_tempPaths[i]);
    ::signal(signal, SIG_DFL);
    ::raise(signal);
}

void installHandlers() {
    for (int s : kFatalSignals) {
        struct sigaction old {};
        // An ignored signal stays ignored (nohup's SIGHUP, a shell's background job's SIGINT).
        if (::sigaction(s, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
        struct sigaction action {};
        action.sa_handler = removeTemporariesAndDie;
        sigemptyset(&action.sa_mask);
        ::sigaction(s, &action, nullptr);
    }
    // Past `ulimit -f`, write() then fails with EFBIG, reported like a full disk, instead of
    // the process dying of SIGXFSZ halfway through a file.
    ::signal(SIGXFSZ, SIG_IGN);
}

int registerTemporary(const std::string& path) {
    if (path.size() >= kMaxPathLength) return -1;
    for (int i = 0; i < kMaxTemporaries; ++i) {
        bool expected = false;
        if (!g_tempInUse[i].load()) {
            std::memcpy(g_tempPaths[i], path.c_str(), path.size() + 1);
            if (g_tempInUse[i].compare_exchange_strong(expected, true)) return i;
        }
    }
    return -1;
}

// Fatal signals wait while it lives: blocked in this thread, deferred by the handler in any
// other (an image library's thread pool, say). When it ends, a signal that came meanwhile
// is delivered.
class SignalsDeferred {
public:
    SignalsDeferred() {
        sigemptyset(&m_blocked);
        for (int s : kFatalSignals) sigaddset(&m_blocked, s);
        ::pthread_sigmask(SIG_BLOCK, &m_blocked, &m_previous);
        g_committing.store(true);
    }
    ~SignalsDeferred() {
        g_committing.store(false);
        ::pthread_sigmask(SIG_SETMASK, &m_previous, nullptr);
        if (const int s = g_deferredSignal.exchange(0)) ::raise(s);
    }
    SignalsDeferred(const SignalsDeferred&) = delete;
    SignalsDeferred& operator=(const SignalsDeferred&) = delete;

private:
    sigset_t m_blocked{}, m_previous{};
};

// ---- Names -----------------------------------------------------------------------------------

// Letters and digits for a hidden name: not a secret (O_EXCL and linkat refuse an existing
// name), just unlikely to clash, so seeded from the clock and the thread, and stepped per call.
std::string randomLetters(int n) {
    static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";
    thread_local uint64_t state = [] {
        timespec now{};
        ::clock_gettime(CLOCK_REALTIME, &now);
        int local = 0;
        return (static_cast<uint64_t>(now.tv_sec) * 1000000007u) ^ static_cast<uint64_t>(now.tv_nsec) ^
               (reinterpret_cast<uintptr_t>(&local) << 16) ^ 0x9e3779b97f4a7c15u;
    }();
    std::string letters(static_cast<size_t>(n), 'x');
    for (char& c : letters) {
        state += 0x9e3779b97f4a7c15u;  // splitmix64
        uint64_t z = state;
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
        z ^= z >> 31;
        c = kAlphabet[z % (sizeof kAlphabet - 1)];
    }
    return letters;
}

// Tries fresh hidden names until create(name) succeeds or fails otherwise than with EEXIST.
template <typename Create>
std::string createUnderHiddenName(const OutputFile& file, const std::string& prefix,
                                  const std::string& suffix, Create create) {
    for (int attempt = 0; attempt < 100; ++attempt) {
        std::string name = prefix + randomLetters(6) + suffix;
        if (create(name)) return name;
        if (errno != EEXIST) throw cannotWrite(file.path(), std::strerror(errno));
    }
    throw cannotWrite(file.path(), std::strerror(EEXIST));
}

bool mayRemoveFromDirectory(const std::string& path, const std::string& directory) {
    struct stat file {}, dir {};
    if (::lstat(path.c_str(), &file) != 0 || ::stat(directory.c_str(), &dir) != 0) return false;
    const uid_t me = ::geteuid();
    return !(dir.st_mode & S_ISVTX) || me == 0 || me == file.st_uid || me == dir.st_uid;
}

// An unnamed (O_TMPFILE) file is linked by its descriptor, linkat(fd, "", AT_EMPTY_PATH):
// Linux 6.10 allows that to the process that opened it, earlier kernels only with
// CAP_DAC_READ_SEARCH (root). Elsewhere it is linked through its /proc/self/fd name, which
// costs a fresh process a walk through /proc: 1-2% more CPU for a 200x200 run (bench/README.md).
bool kernelLinksByDescriptor() {
    if (::geteuid() == 0) return true;
    struct utsname system {};
    if (::uname(&system) != 0) return false;
    int major = 0, minor = 0;
    if (std::sscanf(system.release, "%d.%d", &major, &minor) != 2) return false;
    return major > 6 || (major == 6 && minor >= 10);
}

bool canLinkUnnamedFiles(const std::string& procPath) {
    return kernelLinksByDescriptor() || ::access(procPath.c_str(), F_OK) == 0;
}

// linkat() of an unnamed file to name; false with errno set on failure (EEXIST: taken).
bool linkUnnamed(int fd, const std::string& procPath, const std::string& name) {
    if (::linkat(fd, "", AT_FDCWD, name.c_str(), AT_EMPTY_PATH) == 0) return true;
    if (errno != ENOENT && errno != EPERM) return false;
    return ::linkat(AT_FDCWD, procPath.c_str(), AT_FDCWD, name.c_str(), AT_SYMLINK_FOLLOW) == 0;
}

bool isRegularFile(const std::string& path) {
    struct stat st {};
    return ::lstat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

}  // namespace

// ---- OutputFile ------------------------------------------------------------------------------

std::string OutputFile::hiddenName(const std::string& suffix) const {
    // ".out.tga.XXXXXX<suffix>", cut short if need be to stay within NAME_MAX (255).
    std::string base = m_target.name;
    const size_t room = 255 - (2 + 6 + suffix.size());  // ".", ".XXXXXX", suffix
    if (base.size() > room) base.resize(room);
    return m_target.directory + "/." + base + ".";
}

OutputFile::OutputFile(std::string path, const std::string& suffix)
    : m_path(std::move(path)), m_target(resolveOutputTarget(m_path)), m_suffix(suffix) {
    std::call_once(g_handlersInstalled, installHandlers);
    // Unnamed first, if it can be linked into place later (canLinkUnnamedFiles). Mode 0666,
    // so that the umask applies as to any file the user creates.
    m_fd = ::open(m_target.directory.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0666);
    if (m_fd >= 0) {
        m_procPath = "/proc/self/fd/" + std::to_string(m_fd);
        static const bool canLink = canLinkUnnamedFiles(m_procPath);  // asked once
        if (canLink) {
            m_unnamed = true;
            return;
        }
        ::close(m_fd);
        m_fd = -1;
        m_procPath.clear();
    } else if (errno != EOPNOTSUPP && errno != EISDIR && errno != EINVAL) {
        throw cannotWrite(m_path, std::strerror(errno));
    }
    // A named temporary, created with O_EXCL: never someone else's file, nor a link.
    // (mkstemp makes it 0600, and then fixing the mode took four more system calls.)
    m_tempPath = createUnderHiddenName(*this, hiddenName(suffix), suffix, [&](const std::string& name) {
        m_fd = ::open(name.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        return m_fd >= 0;
    });
    m_slot = registerTemporary(m_tempPath);
}

OutputFile::~OutputFile() {
    if (m_fd >= 0) ::close(m_fd);
    if (!m_committed && !m_tempPath.empty()) ::unlink(m_tempPath.c_str());
    if (m_slot >= 0) g_tempInUse[m_slot].store(false);
}

// All of [data, data + size) through writeSome(p, n, done), which writes up to n bytes at p,
// done bytes into this call's data: again after a signal, a write of nothing a full disk.
template <typename WriteSome>
void OutputFile::writeAll(const void* data, size_t size, const WriteSome& writeSome) {
    const char* p = static_cast<const char*>(data);
    size_t done = 0;
    while (done < size) {
        const ssize_t n = writeSome(p + done, size - done, done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) throw cannotWrite(m_path, std::strerror(n < 0 ? errno : ENOSPC));
        done += static_cast<size_t>(n);
        m_written += static_cast<uint64_t>(n);
    }
}

void OutputFile::write(const void* data, size_t size) {
    writeAll(data, size, [this](const char* p, size_t n, size_t) { return ::write(m_fd, p, n); });
}

void OutputFile::writeAt(const void* data, size_t size, uint64_t offset) {
    writeAll(data, size, [this, offset](const char* p, size_t n, size_t done) {
        return ::pwrite(m_fd, p, n, static_cast<off_t>(offset + done));
    });
}

void OutputFile::closeForExternalWriter() {
    m_external = true;
    if (m_unnamed) return;  // the descriptor is what keeps an unnamed file alive
    if (m_fd >= 0) ::close(m_fd);
    m_fd = -1;
}

// Every byte written is in the file: write() saw each call succeed, and the size agrees
// (a file system that loses a write without saying so is caught here).
void OutputFile::finishWriting() {
    if (m_fd < 0) return;
    if (!m_external) {
        struct stat st {};
        if (::fstat(m_fd, &st) != 0) throw cannotWrite(m_path, std::strerror(errno));
        if (static_cast<uint64_t>(st.st_size) != m_written.load())
            throw cannotWrite(m_path, "the file holds " + std::to_string(st.st_size) + " of the " +
                                          std::to_string(m_written.load()) + " bytes written");
    }
    if (!m_unnamed) {
        const int fd = m_fd;
        m_fd = -1;
        if (::close(fd) != 0) throw cannotWrite(m_path, std::strerror(errno));
    }
}

// Puts the new file at the target, in a way undo() can reverse until removeLeftovers().
void OutputFile::place() {
    const std::string target = m_target.path();
    m_targetWasFile = isRegularFile(target);
    if (m_unnamed && !m_targetWasFile) {
        // Nothing there: link the file in under its name, atomically.
        if (linkUnnamed(m_fd, m_procPath, target)) {
            m_placed = Placed::Linked;
            return;
        }
        if (errno != EEXIST) throw cannotWrite(m_path, std::strerror(errno));
        m_targetWasFile = isRegularFile(target);  // it appeared meanwhile
    }
    if (m_unnamed) {
        // Give the file a hidden name beside the target, to exchange with it.
        m_tempPath = createUnderHiddenName(*this, hiddenName(m_suffix), m_suffix, [&](const std::string& name) {
            return linkUnnamed(m_fd, m_procPath, name);
        });
    }
    // rename() over an existing file makes ext4 (auto_da_alloc) start writing the new file
    // out before it returns: 0.4-1 ms for a 200x200 image, more than rendering it. Exchanging
    // the two names, then unlinking the old file, is just as atomic (the name always holds
    // one complete image), takes ~0.1 ms, and can be undone. Neither makes the image durable
    // across a power failure; that would take fsync(), which no image writer does.
    if (m_targetWasFile) {
        if (::renameat2(AT_FDCWD, m_tempPath.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
            m_placed = Placed::Exchanged;
            return;
        }
        if (errno != EINVAL && errno != ENOSYS && errno != EOPNOTSUPP)
            throw cannotWrite(m_path, std::strerror(errno));
        // No exchange on this file system: keep the old file under a second name, so that
        // undo() can put it back, if that name can be removed afterwards (in a sticky
        // directory, only by the file's or the directory's owner; then rename() fails too).
        if (mayRemoveFromDirectory(target, m_target.directory)) {
            try {
                m_backupPath = createUnderHiddenName(*this, hiddenName(""), "", [&](const std::string& name) {
                    return ::link(target.c_str(), name.c_str()) == 0;
                });
            } catch (const InputError&) {
                m_backupPath.clear();  // no hard links either: replaced for good
            }
        }
    }
    if (::rename(m_tempPath.c_str(), target.c_str()) != 0) {
        const int error = errno;
        if (!m_backupPath.empty()) ::unlink(m_backupPath.c_str());
        m_backupPath.clear();
        throw cannotWrite(m_path, std::strerror(error));
    }
    m_tempPath.clear();
    m_placed = Placed::Renamed;
}

// Best effort, for a file placed when a later one of its group failed.
void OutputFile::undo() {
    const std::string target = m_target.path();
    switch (m_placed) {
        case Placed::Nothing:
            break;
        case Placed::Linked:
            ::unlink(target.c_str());
            break;
        case Placed::Exchanged:
            ::renameat2(AT_FDCWD, m_tempPath.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE);
            break;
        case Placed::Renamed:
            if (!m_backupPath.empty()) {
                if (::rename(m_backupPath.c_str(), target.c_str()) == 0) m_backupPath.clear();
            } else if (!m_targetWasFile) {
                ::unlink(target.c_str());
            }
            break;
    }
    m_placed = Placed::Nothing;
}

// What is left beside the target once the group is placed (or undone): the old file under
// the hidden name, a backup, an unnamed file's descriptor.
void OutputFile::removeLeftovers() {
    if (!m_tempPath.empty()) ::unlink(m_tempPath.c_str());
    if (!m_backupPath.empty()) ::unlink(m_backupPath.c_str());
    m_tempPath.clear();
    m_backupPath.clear();
    if (m_fd >= 0) ::close(m_fd);
    m_fd = -1;
}

void OutputFile::commitTogether(const std::vector<OutputFile*>& files) {
    for (OutputFile* file : files) file->finishWriting();
    const SignalsDeferred deferred;
    size_t placed = 0;
    try {
        for (; placed < files.size(); ++placed) files[placed]->place();
    } catch (...) {
        for (size_t i = placed; i-- > 0;) files[i]->undo();
        for (OutputFile* file : files) file->removeLeftovers();
        throw;
    }
    for (OutputFile* file : files) {
        file->removeLeftovers();
        file->m_committed = true;
    }
}

}  // namespace rt
