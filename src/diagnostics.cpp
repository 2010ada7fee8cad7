#include "raytracer/diagnostics.h"

#include <cstdio>

namespace rt {

ParseError::ParseError(SourceLoc loc, const std::string& message)
    : std::runtime_error(loc.file + ":" + std::to_string(loc.line) + ":" +
                         std::to_string(loc.column) + ": error: " + message),
      m_loc(std::move(loc)),
      m_message(message) {}

std::string formatParseError(const ParseError& error) { return error.what(); }

InputError cannotWrite(const std::string& path, const std::string& why) {
    return InputError("cannot write '" + path + "': " + why);
}

std::string escapeControlCharacters(const std::string& message) {
    std::string out;
    out.reserve(message.size());
    for (const char ch : message) {
        const unsigned char c = static_cast<unsigned char>(ch);
        if (c >= 0x20 && c != 0x7f) {
            out.push_back(ch);
        } else {
            char escaped[8];
            std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
            out += escaped;
        }
    }
    return out;
}

}  // namespace rt
