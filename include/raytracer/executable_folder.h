#pragma once

#include <string>

namespace rt {

// The folder of the running executable, with its trailing '/' ("" if /proc/self/exe cannot be
// read): where the OpenImageIO module and the renderer's dynamic twin are looked for first,
// and what their install directories are relative to.
std::string executableFolder();

}  // namespace rt
