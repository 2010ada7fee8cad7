#pragma once
// The C interface of the OpenImageIO module (src/oiio_module.cpp), opened with dlopen().
// Only C types cross it, and no exception: the module runs on the system's shared libstdc++,
// the renderer on its own static copy (CMakeLists.txt), and the two must never meet.

#include <cstddef>

extern "C" {
// 1 if OpenImageIO can write files with this extension (".png"), else 0.
typedef int (*RtOiioSupportsFn)(const char* extension);
// Encodes 8-bit RGB pixels (rows from the top) in the format of formatExtension: into a
// malloc'ed buffer (*encoded, to be released with RtOiioFreeFn) when the format can be
// encoded in memory, else by writing and verifying the file path itself (*encoded null).
// Returns 0 on success, else writes a message into error.
typedef int (*RtOiioEncodeFn)(const char* path, const char* formatExtension, int width,
                               int height, const unsigned char* rgb, unsigned char** encoded,
                               size_t* encodedSize, char* error, size_t errorSize);
typedef void (*RtOiioFreeFn)(unsigned char* encoded);
}
