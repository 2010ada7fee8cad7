# Standalone benchmark helpers; not part of the top-level build or of CTest.
#   cmake -S bench -B build-bench/bench -G Ninja -DCMAKE_BUILD_TYPE=Release
#   cmake --build build-bench/bench
cmake_minimum_required(VERSION 3.20)
project(raytracer_bench LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_C_STANDARD 99)

# The floor for the 200x200 cases: a process that only writes two TGAs.
add_executable(write_two_tgas write_two_tgas.c)

# Launcher that measures a command's wall time and its own peak RSS (see the file).
add_executable(measure_child measure_child.c)

# The Embree baseline needs Embree 3 and TBB (Debian: apt-get install libembree-dev,
# which brings libtbb-dev); without them it is left out.
find_package(embree 3 QUIET)
find_package(TBB QUIET)
find_package(Threads REQUIRED)
# Embree picks its widest kernels (AVX-512 here) at run time; the baseline's own
# intersector is compiled for the machine it runs on, so that it is not the weak part.
option(EMBREE_BASELINE_NATIVE "Compile embree_baseline with -march=native" ON)
if(embree_FOUND AND TBB_FOUND)
  message(STATUS "Embree ${embree_VERSION} and TBB found: building embree_baseline")
  add_executable(embree_baseline embree_baseline.cpp embree_scene.cpp embree_scene_text.cpp
                 embree_sphere_order.cpp embree_world.cpp embree_world_scene.cpp)
  target_link_libraries(embree_baseline PRIVATE embree TBB::tbb Threads::Threads)
  target_compile_options(embree_baseline PRIVATE -Wall -Wextra -fno-math-errno)
  if(EMBREE_BASELINE_NATIVE)
    target_compile_options(embree_baseline PRIVATE -march=native)
  endif()
else()
  message(STATUS "Embree 3 or TBB not found: embree_baseline is not built")
endif()
