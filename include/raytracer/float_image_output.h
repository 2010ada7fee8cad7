#pragma once

#include <memory>
#include <string>

#include "raytracer/float_image.h"
#include "raytracer/output_file.h"

namespace rt {

// Where -t's floats go: a format OpenImageIO writes with 32-bit float channels (OpenEXR,
// TIFF), encoded in memory and written through an OutputFile, so a full disk is seen and the
// target appears only when complete, like every other image.
class FloatImageDestination {
public:
    // Loads the OpenImageIO module, checks that the format keeps 32-bit floats and opens the
    // temporary: a bad destination fails before any rendering. Throws InputError.
    explicit FloatImageDestination(const std::string& path);
    ~FloatImageDestination();

    // Writes the image, its one channel named channelName, to the temporary. Throws InputError.
    void write(const FloatImage& image, const char* channelName);
    // Renames the written temporary into place. Throws InputError.
    void commit() { m_file->commit(); }
    // The file, to commit several destinations together (OutputFile::commitTogether).
    OutputFile& file() { return *m_file; }

private:
    std::unique_ptr<OutputFile> m_file;
    std::string m_extension;
};

}  // namespace rt
