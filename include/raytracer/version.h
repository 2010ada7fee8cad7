#pragma once

#include <string>

namespace rt {

// What -version prints: the program's version and those of the libraries it was built with.
std::string versionText();

}  // namespace rt
