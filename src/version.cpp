#include "raytracer/version.h"

#include <gmp.h>
#include <glm/detail/setup.hpp>

namespace rt {

std::string versionText() {
    // GMP's version is the linked library's own (gmp_version); GLM is headers only; the
    // OpenImageIO module's version comes from the build (pkg-config), so that -version does not
    // load the module (~200 ms) just to ask it.
    return "raytracer " RAYTRACER_VERSION "\n"
           "GMP " + std::string(gmp_version) + " (linked in)\n"
           "GLM " + std::to_string(GLM_VERSION_MAJOR) + "." + std::to_string(GLM_VERSION_MINOR) + "." +
           std::to_string(GLM_VERSION_PATCH) + "." + std::to_string(GLM_VERSION_REVISION) + " (headers)\n"
           "OpenImageIO " RAYTRACER_OIIO_VERSION " (built against; loaded only for formats other than TGA)\n";
}

}  // namespace rt
