# Unit tests of the library: one GoogleTest binary over every *_test.cpp here (pbrt-v4's
# single pbrt_test binary), each test registered with CTest as "unit.<Suite>.<Name>".
file(GLOB RAYTRACER_UNIT_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")

add_executable(raytracer_unit_tests ${RAYTRACER_UNIT_TEST_SOURCES})
target_link_libraries(raytracer_unit_tests PRIVATE raytracer_core GTest::gtest_main)
target_compile_options(raytracer_unit_tests PRIVATE -Wall -Wextra -Wpedantic)

gtest_discover_tests(raytracer_unit_tests TEST_PREFIX "unit." DISCOVERY_TIMEOUT 60)
# scene_grammar_test.cpp checks README.md, the manual page and the fuzz dictionary.
target_compile_definitions(raytracer_unit_tests PRIVATE RAYTRACER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
