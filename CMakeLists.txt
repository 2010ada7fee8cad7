cmake_minimum_required(VERSION 3.25)
project(raytracer VERSION 1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RAYTRACER_SANITIZE "Build with AddressSanitizer, UndefinedBehaviorSanitizer and LeakSanitizer" OFF)
option(RAYTRACER_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(RAYTRACER_TESTS "Build the tests" ON)
set(RAYTRACER_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "The read-only shared/ folder holding conformance/assignment1")

if(RAYTRACER_FUZZ AND NOT RAYTRACER_TESTS)
    message(FATAL_ERROR "RAYTRACER_FUZZ=ON needs RAYTRACER_TESTS=ON (the fuzz targets are in tests/robustness)")
endif()

if(RAYTRACER_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
endif()

find_package(glm REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx)
# MPFR: the correctly rounded sines, cosines and tangents of a scene's angles.
pkg_check_modules(MPFR REQUIRED IMPORTED_TARGET mpfr)
find_package(Threads REQUIRED)

# The renderer's library: everything but main(), so tests and fuzzers link the same code.
add_library(raytracer_core STATIC
    src/camera_basis.cpp
    src/capped_quadric.cpp
    src/command_line.cpp
    src/cone.cpp
    src/correctly_rounded.cpp
    src/cylinder.cpp
    src/decimal.cpp
    src/depth_origin.cpp
    src/depth_order.cpp
    src/diagnostics.cpp
    src/exact.cpp
    src/float_image_output.cpp
    src/fog.cpp
    src/group.cpp
    src/image_diff.cpp
    src/image_format_limits.cpp
    src/image_output.cpp
    src/intersection_method.cpp
    src/light.cpp
    src/material.cpp
    src/matrix.cpp
    src/nearest_first.cpp
    src/obj_reader.cpp
    src/orthographic_camera.cpp
    src/output_file.cpp
    src/perspective_camera.cpp
    src/plain_sphere_block.cpp
    src/plane.cpp
    src/plane_grid.cpp
    src/ray_parameter.cpp
    src/reference_image.cpp
    src/output_target.cpp
    src/renderer.cpp
    src/scene_parser.cpp
    src/shading.cpp
    src/sphere.cpp
    src/sphere_run.cpp
    src/standard_output.cpp
    src/text_file.cpp
    src/tga_writer.cpp
    src/tokenizer.cpp
    src/transform.cpp
    src/triangle.cpp
    src/version.cpp
)
target_include_directories(raytracer_core PUBLIC include)
target_link_libraries(raytracer_core PUBLIC glm::glm PkgConfig::GMPXX PkgConfig::MPFR Threads::Threads ${CMAKE_DL_LIBS})
# -ffp-contract=off: no fused multiply-adds behind our back; the error bounds assume every
# operation rounds as written (fusing would only shrink errors, but keeps the images
# identical across compilers and flags). -fno-math-errno: sqrt becomes one instruction
# instead of a call into libm that also sets errno, which nothing here reads.
target_compile_options(raytracer_core PRIVATE -Wall -Wextra -Wpedantic -ffp-contract=off -fno-math-errno)
# Where an installed raytracer finds the module: <prefix>/lib/raytracer, from <prefix>/bin.
set(RAYTRACER_INSTALL_MODULE_DIR "lib/raytracer")
file(RELATIVE_PATH module_from_bin "/prefix/bin" "/prefix/${RAYTRACER_INSTALL_MODULE_DIR}")
target_compile_definitions(raytracer_core PRIVATE
    RAYTRACER_OIIO_MODULE_NAME="$<TARGET_FILE_NAME:raytracer_oiio>"
    RAYTRACER_OIIO_MODULE_INSTALL_DIR="${module_from_bin}")

add_executable(raytracer src/main.cpp)
target_link_libraries(raytracer PRIVATE raytracer_core)
target_compile_options(raytracer PRIVATE -Wall -Wextra -Wpedantic)
# A course scene renders in well under a millisecond, so starting the process is most of a
# run: loading and relocating libstdc++ and GMP as shared libraries took ~0.9 ms of the
# ~2.3 ms a 1x1 render took (bench/README.md). Linked in statically they cost nothing at start.
# Not under the sanitizers, whose runtimes need the shared C++ library. The OpenImageIO module
# brings its own shared libstdc++; nothing of C++ crosses its C interface (oiio_module.h).
option(RAYTRACER_STATIC_RUNTIME "Link libstdc++, libgcc, MPFR and GMP into the renderer statically" ON)
find_library(GMP_STATIC_LIBRARY NAMES libgmp.a)
find_library(GMPXX_STATIC_LIBRARY NAMES libgmpxx.a)
find_library(MPFR_STATIC_LIBRARY NAMES libmpfr.a)
set(RAYTRACER_LINKS_RUNTIME_STATICALLY OFF)  # what the package test expects of Depends
if(RAYTRACER_STATIC_RUNTIME AND NOT RAYTRACER_SANITIZE AND GMP_STATIC_LIBRARY AND GMPXX_STATIC_LIBRARY
   AND MPFR_STATIC_LIBRARY)
    set(RAYTRACER_LINKS_RUNTIME_STATICALLY ON)
    # Listed before the shared ones that raytracer_core brings, so the linker takes these.
    target_link_libraries(raytracer PRIVATE ${MPFR_STATIC_LIBRARY} ${GMPXX_STATIC_LIBRARY} ${GMP_STATIC_LIBRARY})
    target_link_options(raytracer PRIVATE -static-libstdc++ -static-libgcc)
endif()

# OpenImageIO costs ~200 ms and >100 MiB just to load, so the renderer never links it: this
# module is opened with dlopen() only when an output name asks for a format other than TGA.
# Through pkg-config: Debian's CMake package for OpenImageIO names /usr/include/opencv4, which
# exists only with OpenCV installed.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# -version names the OpenImageIO it was built against without loading the module.
target_compile_definitions(raytracer_core PRIVATE
    RAYTRACER_VERSION="${PROJECT_VERSION}" RAYTRACER_OIIO_VERSION="${OIIO_VERSION}")
add_library(raytracer_oiio MODULE src/oiio_module.cpp src/oiio_module_float.cpp src/oiio_module_read.cpp)
target_link_libraries(raytracer_oiio PRIVATE PkgConfig::OIIO)
target_include_directories(raytracer_oiio PRIVATE include)
add_dependencies(raytracer raytracer_oiio)

# Image comparison through OpenImageIO: used by the tests and the benchmark's error table.
add_executable(imgcompare tools/imgcompare.cpp)
target_link_libraries(imgcompare PRIVATE PkgConfig::OIIO)
# Every pixel value of an image, exactly: how the tests read -t's floats and -diff's picture.
add_executable(imgdump tools/imgdump.cpp)
target_link_libraries(imgdump PRIVATE PkgConfig::OIIO)

# ---- Installing and packaging --------------------------------------------------------------
# cmake --install build --prefix DIR: DIR/bin/raytracer, the module where it looks for it, and
# the manual page. cpack -G DEB (in build/): the same as a Debian package for /usr.
add_subdirectory(man)
install(TARGETS raytracer RUNTIME DESTINATION bin)
install(TARGETS raytracer_oiio LIBRARY DESTINATION ${RAYTRACER_INSTALL_MODULE_DIR})

set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "raytracer")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_CONTACT "raytracer developers <dev@example.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "exact ray caster for the MIT 6.837 scene format")
# CPack puts the summary first; this is the long description under it.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "Renders the scenes of MIT 6.837's first assignment (an orthographic camera, spheres,
groups, materials) into colour and depth images, deciding every pixel as exact
arithmetic would. Formats other than TGA are written through OpenImageIO.")
set(CPACK_DEBIAN_PACKAGE_SECTION "graphics")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # raytracer_1.0_amd64.deb
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
# Depends from the ELF files themselves (dpkg-shlibdeps): libc6 for the renderer, which has
# libstdc++ and GMP linked in; OpenImageIO's runtime package and the C++ runtime for the module.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_STRIP_FILES ON)
include(CPack)

if(RAYTRACER_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
