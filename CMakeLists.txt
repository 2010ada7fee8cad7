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
find_package(Threads REQUIRED)

# The renderer's library: everything but main(), so tests and fuzzers link the same code.
add_library(raytracer_core STATIC
    src/command_line.cpp
    src/decimal.cpp
    src/depth_origin.cpp
    src/diagnostics.cpp
    src/exact.cpp
    src/group.cpp
    src/image_output.cpp
    src/intersection_method.cpp
    src/material.cpp
    src/orthographic_camera.cpp
    src/output_file.cpp
    src/renderer.cpp
    src/scene_parser.cpp
    src/sphere.cpp
    src/tga_writer.cpp
    src/tokenizer.cpp
)
target_include_directories(raytracer_core PUBLIC include)
target_link_libraries(raytracer_core PUBLIC glm::glm PkgConfig::GMPXX Threads::Threads ${CMAKE_DL_LIBS})
# -ffp-contract=off: no fused multiply-adds behind our back; the error bounds assume every
# operation rounds as written (fusing would only shrink errors, but keeps the images
# identical across compilers and flags). -fno-math-errno: sqrt becomes one instruction
# instead of a call into libm that also sets errno, which nothing here reads.
target_compile_options(raytracer_core PRIVATE -Wall -Wextra -Wpedantic -ffp-contract=off -fno-math-errno)
target_compile_definitions(raytracer_core PRIVATE
    RAYTRACER_OIIO_MODULE_NAME="$<TARGET_FILE_NAME:raytracer_oiio>")

add_executable(raytracer src/main.cpp)
target_link_libraries(raytracer PRIVATE raytracer_core)
target_compile_options(raytracer PRIVATE -Wall -Wextra -Wpedantic)
# A course scene renders in well under a millisecond, so starting the process is most of a
# run: loading and relocating libstdc++ and GMP as shared libraries took ~0.9 ms of the
# ~2.3 ms a 1x1 render took (bench/README.md). Linked in statically they cost nothing at start.
# Not under the sanitizers, whose runtimes need the shared C++ library. The OpenImageIO module
# brings its own shared libstdc++; nothing of C++ crosses its C interface (oiio_module.h).
option(RAYTRACER_STATIC_RUNTIME "Link libstdc++, libgcc and GMP into the renderer statically" ON)
find_library(GMP_STATIC_LIBRARY NAMES libgmp.a)
find_library(GMPXX_STATIC_LIBRARY NAMES libgmpxx.a)
if(RAYTRACER_STATIC_RUNTIME AND NOT RAYTRACER_SANITIZE AND GMP_STATIC_LIBRARY AND GMPXX_STATIC_LIBRARY)
    # Listed before the shared ones that raytracer_core brings, so the linker takes these.
    target_link_libraries(raytracer PRIVATE ${GMPXX_STATIC_LIBRARY} ${GMP_STATIC_LIBRARY})
    target_link_options(raytracer PRIVATE -static-libstdc++ -static-libgcc)
endif()

# OpenImageIO costs ~200 ms and >100 MiB just to load, so the renderer never links it: this
# module is opened with dlopen() only when an output name asks for a format other than TGA.
# Through pkg-config: Debian's CMake package for OpenImageIO names /usr/include/opencv4, which
# exists only with OpenCV installed.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
add_library(raytracer_oiio MODULE src/oiio_module.cpp)
target_link_libraries(raytracer_oiio PRIVATE PkgConfig::OIIO)
target_include_directories(raytracer_oiio PRIVATE include)
add_dependencies(raytracer raytracer_oiio)

# Image comparison through OpenImageIO: used by the tests and the benchmark's error table.
add_executable(imgcompare tools/imgcompare.cpp)
target_link_libraries(imgcompare PRIVATE PkgConfig::OIIO)

if(RAYTRACER_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
