#include "raytracer/diagnostics.h"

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

}  // namespace rt
