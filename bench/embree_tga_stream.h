// A TGA file written band by band from any thread (the Embree baseline's output):
// neither image is ever held whole.

#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace embree_baseline {

constexpr size_t kTgaHeader = 18;

[[noreturn]] inline void tgaFail(const std::string& msg) {
    std::fprintf(stderr, "embree_baseline: error: %s\n", msg.c_str());
    std::exit(1);
}

// A TGA file written band by band (pwrite at the band's offset) from any thread, so
// that neither image is ever held whole: at 4096x4096 that is 96 MiB not resident.
class TgaStream {
public:
    TgaStream(const std::string& path, int w, int h) : m_path(path) {
        m_fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (m_fd < 0) tgaFail("cannot write '" + path + "': " + std::strerror(errno));
        uint8_t hd[kTgaHeader] = {};
        hd[2] = 2;  // uncompressed true-colour
        hd[12] = static_cast<uint8_t>(w & 0xff);
        hd[13] = static_cast<uint8_t>(w >> 8);
        hd[14] = static_cast<uint8_t>(h & 0xff);
        hd[15] = static_cast<uint8_t>(h >> 8);
        hd[16] = 24;
        hd[17] = 0x20;  // rows from the top
        writeAt(hd, sizeof hd, 0);
    }
    TgaStream(const TgaStream&) = delete;
    TgaStream& operator=(const TgaStream&) = delete;

    // Pixels `firstPixel` onwards (counted from the top-left, row by row).
    void writePixels(const uint8_t* bgr, size_t pixels, size_t firstPixel) const {
        writeAt(bgr, pixels * 3, kTgaHeader + firstPixel * 3);
    }

    void close() {
        if (::close(m_fd) != 0) tgaFail("cannot write '" + m_path + "': " + std::strerror(errno));
        m_fd = -1;
    }

private:
    void writeAt(const uint8_t* p, size_t n, size_t offset) const {
        while (n > 0) {
            const ssize_t k = ::pwrite(m_fd, p, n, static_cast<off_t>(offset));
            if (k < 0 && errno == EINTR) continue;
            if (k <= 0) tgaFail("cannot write '" + m_path + "': " + std::strerror(errno));
            p += k;
            n -= static_cast<size_t>(k);
            offset += static_cast<size_t>(k);
        }
    }

    std::string m_path;
    int m_fd = -1;
};

}  // namespace embree_baseline
