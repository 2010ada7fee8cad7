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

// For -t (src/oiio_module_float.cpp).
extern "C" {
// 1 if OpenImageIO writes files with this extension keeping 32-bit float channels, into
// memory (so the caller writes and checks the bytes itself), else 0.
typedef int (*RtOiioSupportsFloatFn)(const char* extension);
// Encodes one channel of 32-bit floats (rows from the top), named channelName, in the format of
// formatExtension into a malloc'ed buffer (*encoded, to be released with RtOiioFreeFn).
// Returns 0 on success, else writes a message into error.
typedef int (*RtOiioEncodeFloatFn)(const char* formatExtension, int width, int height,
                                    const char* channelName, const float* values,
                                    unsigned char** encoded, size_t* encodedSize, char* error,
                                    size_t errorSize);
}

// For -diff (src/oiio_module_read.cpp).
extern "C" {
// Reads the image at path as 8-bit RGB (grey images on all three channels, alpha dropped),
// rows from the top, into rgb (width * height * 3 bytes, the caller's). Returns 0 on success;
// 2 if the image is not width x height (its size then in *actualWidth, *actualHeight, and
// nothing read); 1 on any other failure, with a message in error.
typedef int (*RtOiioReadRgbFn)(const char* path, int width, int height, unsigned char* rgb,
                                int* actualWidth, int* actualHeight, char* error, size_t errorSize);
}
