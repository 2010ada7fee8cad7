#include "raytracer/standard_output.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <fcntl.h>
#include <unistd.h>

#include "raytracer/diagnostics.h"

namespace rt {

// stdio, not iostream: initialising iostreams costs every run a few dozen page faults.
void finishStandardOutput(std::string_view text) {
    errno = 0;
    const bool written = std::fwrite(text.data(), 1, text.size(), stdout) == text.size();
    const bool flushed = std::fflush(stdout) == 0 && !std::ferror(stdout);
    int error = errno;
    const bool closed = std::fclose(stdout) == 0;
    if (error == 0) error = errno;
    if (!written || !flushed || !closed)
        throw InputError("cannot write to standard output: " +
                         std::string(error != 0 ? std::strerror(error) : "write error"));
}

void checkStandardOutputIsOpen() {
    if (::fcntl(STDOUT_FILENO, F_GETFD) == -1)
        throw InputError("cannot write to standard output: " + std::string(std::strerror(errno)));
}

}  // namespace rt
