# Everything ctest runs. Each part has its own folder:
#   unit/        GoogleTest unit tests of the library (one binary)
#   robustness/  bad input of every kind through the real executable, and the fuzz targets
#   images/      image regression against reference_images/ and conformance with ../shared
#   install/     cmake --install into a temporary prefix, and the Debian package from cpack
find_package(GTest REQUIRED)
include(GoogleTest)

find_package(Python3 REQUIRED COMPONENTS Interpreter)

foreach(part unit robustness images install)
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt")
        add_subdirectory(${part})
    endif()
endforeach()
