#include "raytracer/text_file.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <cstdint>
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

}  // namespace

MappedTextFile::MappedTextFile(const std::string& path, const char* what) {
    const std::string named = std::string(what) + " '" + path + "'";
    size_t size = 0;
    const int fd = openTextFile(path, what, named, size);
    if (size > 0) {
        void* data = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
        if (data == MAP_FAILED) {
            const int err = errno;
            ::close(fd);
            throw InputError("cannot read " + named + ": " + std::strerror(err));
        }
        m_data = static_cast<const char*>(data);
        m_size = size;
    }
    ::close(fd);  // the mapping stays
}

MappedTextFile::~MappedTextFile() {
    if (m_data) ::munmap(const_cast<char*>(m_data), m_size);
}

std::string readTextFile(const std::string& path, const char* what) {
    const std::string named = std::string(what) + " '" + path + "'";
    size_t size = 0;
    const int fd = openTextFile(path, what, named, size);
    std::string text;
    text.reserve(size);
    adviseHugePages(text.data(), text.capacity());
    text.resize(size);
    size_t got = 0;
    while (got < text.size()) {
        const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const int err = errno;
            ::close(fd);
            throw InputError("cannot read " + named + ": " + std::strerror(err));
        }
        if (n == 0) break;
        got += static_cast<size_t>(n);
    }
    ::close(fd);
    text.resize(got);
    return text;
}

}  // namespace rt
