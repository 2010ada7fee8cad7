#include "raytracer/text_file.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <cstdint>
#include <mutex>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "raytracer/diagnostics.h"

namespace rt {

namespace {

// A text of tens of megabytes is read into memory the system has not yet given us: asked for
// in 2 MiB pages where it can (transparent huge pages in their "madvise" mode), it takes a few
// dozen page faults instead of one for every 4 KiB (21,000 for a million spheres' 85 MB).
void adviseHugePages(char* data, size_t size) {
    constexpr uintptr_t kHuge = uintptr_t{2} << 20;
    const uintptr_t begin = (reinterpret_cast<uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
    const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + size) & ~(kHuge - 1);
    if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice only
}

// The regular file at path, open, and its size; refused as readTextFile says.
int openTextFile(const std::string& path, const char* what, const std::string& named, size_t& size) {
    // O_NONBLOCK: opening a FIFO must not wait for a writer (it is refused below).
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) throw InputError("cannot open " + named + ": " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        const bool isDir = S_ISDIR(st.st_mode);
        ::close(fd);
        throw InputError("cannot read " + named + ": " + (isDir ? "it is a directory" : "not a regular file"));
    }
    // A scene is text: a million spheres take under 100 MB. Anything near the size of memory
    // is refused before a byte is read.
    constexpr long long kMaxBytes = 4LL << 30;
    if (st.st_size > kMaxBytes) {
        ::close(fd);
        throw InputError("cannot read " + named + ": it is " + std::to_string(st.st_size >> 20) + " MiB, and " +
                         what + "s are limited to " + std::to_string(kMaxBytes >> 20) + " MiB");
    }
    size = static_cast<size_t>(st.st_size);
    return fd;
}

// Reads up to size bytes of fd into into, retrying after a signal; returns how many there
// were (fewer when the file was cut short since its size was taken). On an error closes fd
// and throws.
size_t readUpTo(int fd, char* into, size_t size, const std::string& named) {
    size_t got = 0;
    while (got < size) {
        const ssize_t n = ::read(fd, into + got, size - got);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const int err = errno;
            ::close(fd);
            throw InputError("cannot read " + named + ": " + std::strerror(err));
        }
        if (n == 0) break;
        got += static_cast<size_t>(n);
    }
    return got;
}

// ---- A mapped file truncated under us -------------------------------------------------------
// The one guarded mapping (null: none), for the SIGBUS handler, which reads only these and
// calls only mmap (a system call) and the handler it replaced.
std::atomic<const char*> g_guardedBegin{nullptr};
std::atomic<size_t> g_guardedSize{0};
std::atomic<bool> g_guardedLost{false};
size_t g_pageSize = 4096;
struct sigaction g_previousBusAction {};
std::once_flag g_busHandlerInstalled;
std::mutex g_guardMutex;  // taking and giving up the guard (not in the handler)

extern "C" void onBusError(int signal, siginfo_t* info, void* context) {
    const char* begin = g_guardedBegin.load();
    const char* at = static_cast<const char*>(info->si_addr);
    if (begin && at >= begin && at < begin + g_guardedSize.load()) {
        // A page of the file that is no longer there: zeros in its place (a private anonymous
        // page over it), and the loss noted; the read then goes on.
        const uintptr_t page = reinterpret_cast<uintptr_t>(at) & ~(uintptr_t{g_pageSize} - 1);
        if (::mmap(reinterpret_cast<void*>(page), g_pageSize, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED, -1,
                   0) != MAP_FAILED) {
            g_guardedLost.store(true);
            return;
        }
    }
    // Not ours: what was there before (a sanitizer's handler, or the default action, which
    // the faulting instruction meets again on return).
    if (g_previousBusAction.sa_flags & SA_SIGINFO) {
        g_previousBusAction.sa_sigaction(signal, info, context);
    } else if (g_previousBusAction.sa_handler != SIG_DFL && g_previousBusAction.sa_handler != SIG_IGN) {
        g_previousBusAction.sa_handler(signal);
    } else {
        ::signal(SIGBUS, SIG_DFL);
    }
}

void installBusHandler() {
    g_pageSize = static_cast<size_t>(::sysconf(_SC_PAGESIZE));
    struct sigaction action {};
    action.sa_sigaction = onBusError;
    action.sa_flags = SA_SIGINFO;
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGBUS, &action, &g_previousBusAction);
}

}  // namespace

MappedTextFile::MappedTextFile(const std::string& path, const char* what)
    : m_named(std::string(what) + " '" + path + "'") {
    const std::string& named = m_named;
    size_t size = 0;
    const int fd = openTextFile(path, what, named, size);
    if (size > 0 && size < kCopiedBelow) {
        // A course scene is under a kilobyte: one read() into memory of our own costs less
        // than the mapping, its page fault, the SIGBUS handler and the munmap. A copy cannot
        // lose pages; a file cut short between fstat and read is reported all the same.
        m_copy = std::make_unique<char[]>(size);
        const size_t got = readUpTo(fd, m_copy.get(), size, named);
        ::close(fd);
        if (got < size) throw InputError("cannot read " + named + ": it was truncated while it was read");
        m_data = m_copy.get();
        m_size = size;
        return;
    }
    if (size > 0) {
        void* data = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
        if (data == MAP_FAILED) {
            const int err = errno;
            ::close(fd);
            throw InputError("cannot read " + named + ": " + std::strerror(err));
        }
        m_data = static_cast<const char*>(data);
        m_size = size;
        std::call_once(g_busHandlerInstalled, installBusHandler);
        std::lock_guard lock(g_guardMutex);
        if (g_guardedBegin.load() == nullptr) {  // one mapping at a time is guarded (a scene's)
            g_guardedSize.store(size);
            g_guardedLost.store(false);
            g_guardedBegin.store(m_data);
            m_guarded = true;
        }
    }
    ::close(fd);  // the mapping stays
}

MappedTextFile::~MappedTextFile() {
    if (m_guarded) {
        std::lock_guard lock(g_guardMutex);
        g_guardedBegin.store(nullptr);
    }
    if (m_data && !m_copy) ::munmap(const_cast<char*>(m_data), m_size);
}

void MappedTextFile::checkUnchanged() const {
    if (m_guarded && g_guardedLost.load()) throw InputError("cannot read " + m_named + ": it was truncated while it was read");
}

std::string readTextFile(const std::string& path, const char* what) {
    const std::string named = std::string(what) + " '" + path + "'";
    size_t size = 0;
    const int fd = openTextFile(path, what, named, size);
    std::string text;
    text.reserve(size);
    adviseHugePages(text.data(), text.capacity());
    text.resize(size);
    const size_t got = readUpTo(fd, text.data(), text.size(), named);
    ::close(fd);
    text.resize(got);
    return text;
}

}  // namespace rt
