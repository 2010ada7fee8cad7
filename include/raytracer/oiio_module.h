#pragma once
// The C interface of the OpenImageIO module (src/oiio_module.cpp), opened with dlopen().

#include <cstddef>

extern "C" {
// 1 if OpenImageIO can write files with this extension (".png"), else 0.
typedef int (*RtOiioSupportsFn)(const char* extension);
// Writes 8-bit RGB pixels (rows from the top) to path in the format of formatExtension;
// returns 0 on success, else writes a message into error.
typedef int (*RtOiioWriteFn)(const char* path, const char* formatExtension, int width,
                              int height, const unsigned char* rgb, char* error,
                              size_t errorSize);
}
