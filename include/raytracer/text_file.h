#pragma once

#include <string>

namespace rt {

// The whole of a text file the program reads (a scene, a mesh), refusing what is not a regular
// file (a directory, a FIFO: opened without waiting for a writer) and anything over 4 GiB
// before a byte is read. Throws InputError "cannot open|read <what> 'path': why".
std::string readTextFile(const std::string& path, const char* what);

}  // namespace rt
