#pragma once

#include "raytracer/image.h"
#include "raytracer/output_file.h"

namespace rt {

// Largest width or height a TGA header can state.
inline constexpr int kMaxTgaDimension = 65535;

// Uncompressed 24-bit TGA: an 18-byte header (image type 2, descriptor 0x20: top-left
// origin), then rows from the top, each pixel as B, G, R.
void writeTga(const Image& image, OutputFile& file);

}  // namespace rt
