#include "raytracer/reference_image.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

#include "raytracer/diagnostics.h"
#include "raytracer/image_output.h"
#include "raytracer/oiio_module.h"

namespace rt {

Image readReferenceImage(const std::string& path, int width, int height) {
    auto cannotRead = [&](const std::string& why) {
        return InputError("cannot read reference image '" + path + "': " + why);
    };
    // The file system's own words for the common failures (OpenImageIO's are vaguer).
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) throw cannotRead(std::strerror(errno));
    if (S_ISDIR(st.st_mode)) throw cannotRead(std::strerror(EISDIR));
    if (!S_ISREG(st.st_mode)) throw cannotRead("not a regular file");
    std::string error;
    const auto read = reinterpret_cast<RtOiioReadRgbFn>(oiioFunction("rt_oiio_read_rgb", error));
    if (!read) throw cannotRead(error);
    Image image(width, height);
    char message[512] = "";
    int actualWidth = 0, actualHeight = 0;
    const int status = read(path.c_str(), width, height, image.row(0), &actualWidth,
                            &actualHeight, message, sizeof message);
    if (status == 2)
        throw InputError("reference image '" + path + "' is " + std::to_string(actualWidth) + "x" +
                         std::to_string(actualHeight) + " but the render is " + std::to_string(width) + "x" +
                         std::to_string(height));
    if (status != 0) throw cannotRead(message);
    return image;
}

}  // namespace rt
