#include "raytracer/output_target.h"

#include <cerrno>
#include <climits>
#include <cstring>
#include <sys/stat.h>
#include <unistd.h>

#include "raytracer/diagnostics.h"

namespace rt {

namespace {

std::string directoryOf(const std::string& path) {
    const size_t slash = path.rfind('/');
    if (slash == std::string::npos) return ".";
    if (slash == 0) return "/";
    return path.substr(0, slash);
}

std::string baseNameOf(const std::string& path) {
    const size_t slash = path.rfind('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

// Why a file of this kind must not be replaced by an image, or "" if it may.
const char* refusalFor(mode_t mode) {
    if (S_ISREG(mode)) return "";
    if (S_ISDIR(mode)) return "Is a directory";
    if (S_ISFIFO(mode)) return "it is a named pipe, not a regular file";
    if (S_ISCHR(mode) || S_ISBLK(mode)) return "it is a device, not a regular file";
    if (S_ISSOCK(mode)) return "it is a socket, not a regular file";
    return "it is not a regular file";
}

}  // namespace

OutputTarget resolveOutputTarget(const std::string& path) {
    if (path.empty() || path.back() == '/') throw cannotWrite(path, "not a file name");
    // Follow the last component's symlinks as open() would (at most 40, the kernel's limit);
    // the directories above it the kernel follows by itself.
    std::string current = path;
    OutputTarget target;
    for (int hops = 0;; ++hops) {
        if (hops > 40) throw cannotWrite(path, std::strerror(ELOOP));
        struct stat st {};
        if (::lstat(current.c_str(), &st) != 0) {
            if (errno != ENOENT) throw cannotWrite(path, std::strerror(errno));
            break;  // nothing there yet (or no directory: said below)
        }
        if (!S_ISLNK(st.st_mode)) {
            const char* refusal = refusalFor(st.st_mode);
            if (*refusal) throw cannotWrite(path, refusal);
            target.exists = true;
            break;
        }
        char link[PATH_MAX];
        const ssize_t n = ::readlink(current.c_str(), link, sizeof link - 1);
        if (n < 0) throw cannotWrite(path, std::strerror(errno));
        if (n == 0) throw cannotWrite(path, std::strerror(ENOENT));
        const std::string destination(link, static_cast<size_t>(n));
        current = destination[0] == '/' ? destination : directoryOf(current) + "/" + destination;
        if (current.back() == '/') throw cannotWrite(path, "Is a directory");
    }
    target.directory = directoryOf(current);
    target.name = baseNameOf(current);
    struct stat dir {};
    if (::stat(target.directory.c_str(), &dir) != 0) throw cannotWrite(path, std::strerror(errno));
    if (!S_ISDIR(dir.st_mode)) throw cannotWrite(path, std::strerror(ENOTDIR));
    target.directoryDevice = dir.st_dev;
    target.directoryInode = dir.st_ino;
    return target;
}

}  // namespace rt
