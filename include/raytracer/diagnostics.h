#pragma once
// Errors the program reports to its user. Every failure the user can cause is one of these,
// caught in main() and printed as one line: "raytracer: file:line:col: error: message".

#include <cstdint>
#include <stdexcept>
#include <string>

namespace rt {

// A position in a scene file, counted from 1 like every editor and compiler counts it.
// 64-bit: a scene may be up to 4 GiB on one line.
struct SourceLoc {
    std::string file;
    int64_t line = 0;
    int64_t column = 0;
};

// Bad scene text: names where it is.
class ParseError : public std::runtime_error {
public:
    ParseError(SourceLoc loc, const std::string& message);
    const SourceLoc& loc() const { return m_loc; }
    const std::string& message() const { return m_message; }

private:
    SourceLoc m_loc;
    std::string m_message;
};

// A bad command line: exit code 2, like other Unix tools.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Anything else the user's input or file system causes (unreadable input, unwritable output,
// an image too large for memory): exit code 1.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// "cannot write 'path': why", the one form of every failure to write an output.
InputError cannotWrite(const std::string& path, const std::string& why);

// The message with each control character (a newline, a tab, ESC, DEL) shown as \xNN, as
// describe() shows a scene token: a file name or an argument cannot split an error line.
std::string escapeControlCharacters(const std::string& message);

// "file:line:col: error: message".
std::string formatParseError(const ParseError& error);

}  // namespace rt
