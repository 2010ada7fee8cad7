#pragma once

#include <memory>
#include <string>

#include "raytracer/image.h"
#include "raytracer/image_bands.h"
#include "raytracer/oiio_module.h"
#include "raytracer/output_file.h"
#include "raytracer/tga_writer.h"

namespace rt {

// An image destination chosen by the file's extension: ".tga" is written by our own writer;
// any other extension goes through OpenImageIO, loaded from a module on demand (it costs
// about 200 ms and 100+ MiB to load, more than a whole small render).
// ".png" for "dir/x.PNG"; "" if the name has no extension.
std::string lowerExtensionOf(const std::string& path);

// A function of the OpenImageIO module (src/oiio_module*.cpp), which is loaded on the first
// call; null, with the reason in error, if the module or the function is not to be had.
void* oiioFunction(const char* name, std::string& error);
// The module's rt_oiio_free, for the buffers its functions return (the module loaded).
RtOiioFreeFn oiioFree();

class ImageDestination {
public:
    // Opens the temporary file now and, for non-TGA names, checks that the format is known:
    // a bad destination fails before any rendering. Throws InputError.
    explicit ImageDestination(const std::string& path);
    ~ImageDestination();

    // For a TGA name: a sink that writes the rows of a width x height image into the temporary
    // as the renderer finishes them (ImageBands), so that the image is never held whole; null
    // for other formats, which OpenImageIO encodes (and checks) whole. Throws
    // std::invalid_argument for a size a TGA cannot hold.
    RowSink* rowSink(int width, int height);
    // Writes the image to the temporary; after rowSink, checks instead that every row came
    // (image unused). Throws InputError.
    void write(const Image& image);
    // Puts the written image in place (alone: see file()). Throws InputError.
    void commit() { m_file->commit(); }
    // The file, to commit several destinations together (OutputFile::commitTogether).
    OutputFile& file() { return *m_file; }

private:
    std::unique_ptr<OutputFile> m_file;
    std::unique_ptr<TgaRowWriter> m_rows;  // after rowSink
    bool m_isTga;
};

// Refuses, before anything is rendered, an image its format cannot hold (a JPEG over 65500
// pixels wide, say: image_format_limits.h). Throws InputError.
void checkImageFitsFormat(const std::string& path, int width, int height);

}  // namespace rt
