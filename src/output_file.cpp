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
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "raytracer/diagnostics.h"

namespace rt {

namespace {

// The temporaries alive now, for the signal handler, which may only call unlink() and read
// preallocated memory. A render has at most a handful of outputs.
constexpr int kMaxTemporaries = 8;
constexpr size_t kMaxPathLength = 4096;
char g_tempPaths[kMaxTemporaries][kMaxPathLength];
std::atomic<bool> g_tempInUse[kMaxTemporaries];
std::once_flag g_handlersInstalled;

extern "C" void removeTemporariesAndDie(int signal) {
    for (int i = 0; i < kMaxTemporaries; ++i)
        if (g_tempInUse[i].load()) ::unlink(g_tempPaths[i]);
    ::signal(signal, SIG_DFL);
    ::raise(signal);
}

void installHandlers() {
    for (int s : {SIGINT, SIGTERM, SIGHUP}) {
        struct sigaction action {};
        action.sa_handler = removeTemporariesAndDie;
        sigemptyset(&action.sa_mask);
        ::sigaction(s, &action, nullptr);
    }
}

int registerTemporary(const std::string& path) {
    std::call_once(g_handlersInstalled, installHandlers);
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

std::string directoryOf(const std::string& path) {
    const size_t slash = path.rfind('/');
    if (slash == std::string::npos) return ".";
    if (slash == 0) return "/";
    return path.substr(0, slash);
}

// Letters and digits for a temporary's name: not a secret (O_EXCL makes the name safe), just
// unlikely to clash, so seeded from the clock and the thread, and stepped per call.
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

std::string baseNameOf(const std::string& path) {
    const size_t slash = path.rfind('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

OutputFile::OutputFile(std::string path, const std::string& suffix) : m_path(std::move(path)) {
    if (m_path.empty() || m_path.back() == '/')
        throw cannotWrite(m_path, "not a file name");
    // A hidden name beside the target: ".out.tga.XXXXXX<suffix>".
    // Cut the name short if need be, so the temporary's name stays within NAME_MAX (255).
    std::string base = baseNameOf(m_path);
    const size_t room = 255 - (2 + 6 + suffix.size());  // ".", ".XXXXXX", suffix
    if (base.size() > room) base.resize(room);
    // Created with O_EXCL (never someone else's file, nor a link) and mode 0666, so that the
    // umask applies as to any file the user creates. (mkstemp makes it 0600, and then fixing
    // the mode took four more system calls per image.) Six letters drawn afresh on a clash.
    const std::string prefix = directoryOf(m_path) + "/." + base + ".";
    for (int attempt = 0; attempt < 100 && m_fd < 0; ++attempt) {
        std::string name = prefix + randomLetters(6) + suffix;
        m_fd = ::open(name.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (m_fd >= 0) {
            m_tempPath = std::move(name);
        } else if (errno != EEXIST) {
            throw cannotWrite(m_path, std::strerror(errno));
        }
    }
    if (m_fd < 0) throw cannotWrite(m_path, std::strerror(EEXIST));
    m_slot = registerTemporary(m_tempPath);
}

OutputFile::~OutputFile() {
    if (m_fd >= 0) ::close(m_fd);
    if (!m_committed && !m_tempPath.empty()) ::unlink(m_tempPath.c_str());
    if (m_slot >= 0) g_tempInUse[m_slot].store(false);
}

void OutputFile::write(const void* data, size_t size) {
    const char* p = static_cast<const char*>(data);
    while (size > 0) {
        const ssize_t n = ::write(m_fd, p, size);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0)
            throw cannotWrite(m_path, std::strerror(n < 0 ? errno : ENOSPC));
        p += n;
        size -= static_cast<size_t>(n);
    }
}

void OutputFile::closeForExternalWriter() {
    if (m_fd >= 0) ::close(m_fd);
    m_fd = -1;
}

void OutputFile::commit() {
    if (m_fd >= 0) {
        const int fd = m_fd;
        m_fd = -1;
        if (::close(fd) != 0)
            throw cannotWrite(m_path, std::strerror(errno));
    }
    if (replaceByExchange()) return;
    if (::rename(m_tempPath.c_str(), m_path.c_str()) != 0)
        throw cannotWrite(m_path, std::strerror(errno));
    m_committed = true;
}

// rename() over an existing file makes ext4 (auto_da_alloc) start writing the new file out
// before it returns: 0.4-1 ms for a 200x200 image, more than rendering it. Exchanging the two
// names and then unlinking the old file is just as atomic (the name always holds one complete
// image) and takes ~0.1 ms. Neither makes the image durable across a power failure; that
// would take fsync(), which no image writer does.
bool OutputFile::replaceByExchange() {
    struct stat target {};
    if (::lstat(m_path.c_str(), &target) != 0 || !S_ISREG(target.st_mode)) return false;
    if (::renameat2(AT_FDCWD, m_tempPath.c_str(), AT_FDCWD, m_path.c_str(), RENAME_EXCHANGE) != 0)
        return false;  // not supported here, say: rename() decides
    if (::unlink(m_tempPath.c_str()) != 0) {
        // What we swapped out was replaced by something that is not a file after all (a
        // directory, between lstat and the exchange): put it back and let rename() decide.
        if (::renameat2(AT_FDCWD, m_tempPath.c_str(), AT_FDCWD, m_path.c_str(), RENAME_EXCHANGE) == 0)
            return false;
    }
    m_committed = true;
    return true;
}

}  // namespace rt
