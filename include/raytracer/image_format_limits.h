#pragma once

#include <string>

namespace rt {

// Why an image of this size cannot be written in the format of this extension (lower case,
// with its dot: ".jpg"), or "" if nothing is known against it. Known limits of the formats
// OpenImageIO 2.4 writes here, checked before rendering: past them a writer fails only after
// the render, and libjpeg's calls exit() from inside the library.
std::string formatRefusal(const std::string& extension, int width, int height);

}  // namespace rt
