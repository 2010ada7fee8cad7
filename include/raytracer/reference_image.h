#pragma once

#include <string>

#include "raytracer/image.h"

namespace rt {

// The image at path, in any format OpenImageIO reads, as 8-bit RGB. It must be width x height
// (the render's size): anything else is refused before its pixels are read. Throws InputError.
Image readReferenceImage(const std::string& path, int width, int height);

}  // namespace rt
