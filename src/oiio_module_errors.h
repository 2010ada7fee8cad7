#pragma once
// What every entry point of the OpenImageIO module shares (oiio_module*.cpp): its C interface
// lets no exception through, and reports a failure as status 1 with a message.

#include <cstddef>
#include <cstring>
#include <exception>
#include <new>
#include <string>

namespace rt::oiio {

// message into the caller's buffer of errorSize bytes, cut short and always terminated.
inline void copyMessage(const std::string& message, char* error, size_t errorSize) {
    if (errorSize == 0) return;
    std::strncpy(error, message.c_str(), errorSize - 1);
    error[errorSize - 1] = '\0';
}

// body()'s status, or 1 with the message of whatever it threw.
template <typename Body>
int statusOf(Body&& body, char* error, size_t errorSize) noexcept {
    try {
        return body();
    } catch (const std::bad_alloc&) {
        copyMessage("out of memory", error, errorSize);
    } catch (const std::exception& e) {
        copyMessage(e.what(), error, errorSize);
    } catch (...) {
        copyMessage("OpenImageIO failed", error, errorSize);
    }
    return 1;
}

}  // namespace rt::oiio
