#include "raytracer/executable_folder.h"

#include <limits.h>
#include <unistd.h>

namespace rt {

std::string executableFolder() {
    char exe[PATH_MAX];
    const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0) return {};
    exe[n] = '\0';
    const std::string path = exe;
    return path.substr(0, path.rfind('/') + 1);
}

}  // namespace rt
