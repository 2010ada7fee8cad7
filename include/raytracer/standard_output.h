#pragma once

#include <string_view>

namespace rt {

// Writes text as the program's last words on stdout, flushes and closes it. A full disk, a
// closed descriptor or a broken pipe throws InputError ("cannot write to standard output:
// ..."): a command whose output is lost must not exit 0 as if it had been read.
void finishStandardOutput(std::string_view text);

// Throws InputError if stdout is closed: a command that will print must say so before it
// opens a file, which would otherwise get descriptor 1 and the text meant for stdout.
void checkStandardOutputIsOpen();

}  // namespace rt
