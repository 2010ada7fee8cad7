// The only code that touches OpenImageIO at run time: a module the renderer opens on demand.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cstdlib>
#include <cstring>
#include <vector>
#include <memory>
#include <string>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "oiio_module_errors.h"
#include "raytracer/oiio_module.h"

namespace {

}  // namespace

extern "C" __attribute__((visibility("default"))) int rt_oiio_supports(const char* extension) noexcept {
    try {
        // OpenImageIO knows a format by the extensions its plug-ins list.
        const std::string ext = extension[0] == '.' ? extension + 1 : extension;
        auto out = OIIO::ImageOutput::create("x." + ext);
        return out != nullptr ? 1 : 0;
    } catch (...) {
        return 0;
    }
}

namespace {

// Formats whose 8-bit RGB round trip is exact: their written pixels must read back as given.
// (The others, JPEG, WebP, HEIF, GIF's palette, HDR's shared exponent, may change pixels:
// they must read back at the right size.)
bool isLossless(const std::string& formatName) {
    for (const char* name : {"bmp", "dpx", "fits", "iff", "openexr", "png", "pnm", "rla", "sgi", "targa", "tiff"})
        if (formatName == name) return true;
    return false;
}

// An anonymous file in memory (memfd), for the writers that only write to a named file: they
// write it through /proc/self/fd/N, and what they wrote is then copied out.
class MemoryFile {
public:
    MemoryFile() : m_fd(::memfd_create("raytracer-image", MFD_CLOEXEC)) {
        if (m_fd >= 0) m_path = "/proc/self/fd/" + std::to_string(m_fd);
        if (m_fd >= 0 && ::access(m_path.c_str(), F_OK) != 0) m_path.clear();
    }
    ~MemoryFile() {
        if (m_fd >= 0) ::close(m_fd);
    }
    MemoryFile(const MemoryFile&) = delete;
    MemoryFile& operator=(const MemoryFile&) = delete;
    bool usable() const { return !m_path.empty(); }
    const std::string& path() const { return m_path; }
    bool writeAll(const std::vector<unsigned char>& bytes) const {
        size_t done = 0;
        while (done < bytes.size()) {
            const ssize_t n = ::pwrite(m_fd, bytes.data() + done, bytes.size() - done, static_cast<off_t>(done));
            if (n <= 0) return false;
            done += static_cast<size_t>(n);
        }
        return true;
    }
    bool readAll(std::vector<unsigned char>& bytes) const {
        struct stat st {};
        if (::fstat(m_fd, &st) != 0) return false;
        bytes.resize(static_cast<size_t>(st.st_size));
        size_t done = 0;
        while (done < bytes.size()) {
            const ssize_t n = ::pread(m_fd, bytes.data() + done, bytes.size() - done, static_cast<off_t>(done));
            if (n <= 0) return false;
            done += static_cast<size_t>(n);
        }
        return true;
    }

private:
    int m_fd;
    std::string m_path;
};

// Decodes what was written (bytes in memory, or else the file at path) and checks it: the
// right size, and for a lossless format the very pixels given. A writer that lost data
// without saying so (many ignore a failed write) is caught here.
bool verify(const std::string& formatExtension, const std::string& formatName,
            const std::vector<unsigned char>* bytes, const std::string& path, int width, int height,
            const unsigned char* rgb, std::string& why) {
    auto in = OIIO::ImageInput::create(formatExtension.substr(1));
    if (!in) {
        why = "the written image cannot be read back to check it: " + OIIO::geterror();
        return false;
    }
    OIIO::Filesystem::IOMemReader memory(bytes ? bytes->data() : nullptr, bytes ? bytes->size() : 0);
    MemoryFile copy;  // for a reader that only reads named files
    std::string name = path;
    if (bytes && in->supports("ioproxy") && in->set_ioproxy(&memory)) {
        name = "image" + formatExtension;
    } else if (bytes) {
        if (!copy.usable() || !copy.writeAll(*bytes)) {
            why = "cannot copy the written image to memory to check it";
            return false;
        }
        name = copy.path();
    }
    OIIO::ImageSpec spec;
    std::vector<unsigned char> check(static_cast<size_t>(width) * height * 3);
    if (!in->open(name, spec) || in->spec().width != width || in->spec().height != height ||
        !in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, check.data())) {
        const std::string error = in->geterror();
        why = "the written image does not read back" + (error.empty() ? std::string() : ": " + error);
        return false;
    }
    if (isLossless(formatName) && std::memcmp(check.data(), rgb, check.size()) != 0) {
        why = "the written image reads back with other pixels (OpenImageIO's " + formatName + " writer)";
        return false;
    }
    return true;
}

// Encodes into memory, so that the caller writes the bytes itself and sees every failed write
// (some of OpenImageIO's writers ignore a full disk, and libjpeg's default error handler,
// which OpenImageIO's JPEG writer keeps, calls exit() on a failed write). Writers that can
// write to memory do so through an IOProxy; the others write a memfd by its /proc name.
// Either way the result is decoded and checked before it is handed over. Only without /proc
// is path itself written (and checked).
int encode(const char* path, const char* formatExtension, int width, int height,
           const unsigned char* rgb, unsigned char** encoded, size_t* encodedSize, char* error,
           size_t errorSize) {
    *encoded = nullptr;
    *encodedSize = 0;
    auto out = OIIO::ImageOutput::create(std::string("x") + formatExtension);
    if (!out) {
        rt::oiio::copyMessage("no image format for '" + std::string(formatExtension) + "'", error, errorSize);
        return 1;
    }
    const std::string formatName = out->format_name();
    const OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
    // The pixels, with slack after the last row: OpenImageIO 2.4's HEIF/AVIF writer copies
    // each scanline with a few bytes more than it holds (AddressSanitizer: a read 8 bytes past
    // a 600-pixel image), which past the last row is past the buffer.
    std::vector<unsigned char> padded(rgb, rgb + static_cast<size_t>(width) * height * 3);
    padded.resize(padded.size() + 64);
    rgb = padded.data();
    std::vector<unsigned char> bytes;
    MemoryFile memory;
    bool inMemory = true;
    bool written = false;
    if (out->supports("ioproxy")) {
        OIIO::Filesystem::IOVecOutput proxy(bytes);
        written = out->set_ioproxy(&proxy) && out->open(std::string("image") + formatExtension, spec) &&
                  out->write_image(OIIO::TypeDesc::UINT8, rgb) && out->close();
    } else if (memory.usable()) {
        written = out->open(memory.path(), spec) && out->write_image(OIIO::TypeDesc::UINT8, rgb) &&
                  out->close();
        if (written && !memory.readAll(bytes)) {
            rt::oiio::copyMessage("cannot read the encoded image back from memory", error, errorSize);
            return 1;
        }
    } else {
        inMemory = false;
        written = out->open(path, spec) && out->write_image(OIIO::TypeDesc::UINT8, rgb) && out->close();
    }
    if (!written) {
        const std::string message = out->geterror();
        rt::oiio::copyMessage(message.empty() ? "OpenImageIO's " + formatName + " writer failed" : message, error,
                    errorSize);
        return 1;
    }
    std::string why;
    if (!verify(formatExtension, formatName, inMemory ? &bytes : nullptr, path, width, height, rgb, why)) {
        rt::oiio::copyMessage(why, error, errorSize);
        return 1;
    }
    if (!inMemory) return 0;
    *encoded = static_cast<unsigned char*>(std::malloc(bytes.size() ? bytes.size() : 1));
    if (!*encoded) {
        rt::oiio::copyMessage("out of memory", error, errorSize);
        return 1;
    }
    std::memcpy(*encoded, bytes.data(), bytes.size());
    *encodedSize = bytes.size();
    return 0;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int rt_oiio_encode(
    const char* path, const char* formatExtension, int width, int height,
    const unsigned char* rgb, unsigned char** encoded, size_t* encodedSize, char* error,
    size_t errorSize) noexcept {
    const int status = rt::oiio::statusOf(
        [&] { return encode(path, formatExtension, width, height, rgb, encoded, encodedSize, error, errorSize); },
        error, errorSize);
    if (status != 0) {
        std::free(*encoded);
        *encoded = nullptr;
        *encodedSize = 0;
    }
    return status;
}

extern "C" __attribute__((visibility("default"))) void rt_oiio_free(unsigned char* encoded) {
    std::free(encoded);
}
