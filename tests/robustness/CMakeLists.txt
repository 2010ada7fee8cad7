# Robustness: bad input of every kind through the real executable, and the fuzz targets.
#
#   run_case.py        the driver; its case table (cases.py) is the single source of truth for
#                      the test list below and for ERRORS.md
#   fuzz/              libFuzzer targets, their seed corpora, dictionaries and regressions
#
# Every test is named robustness.<class>.<case>. A test that cannot run here (no tmpfs mount,
# a machine with so much memory that the "too large" image fits) exits 77: ctest shows it as
# skipped, with the reason in its output.

set(ROBUSTNESS_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
set(ROBUSTNESS_WORK "${CMAKE_CURRENT_BINARY_DIR}/work")
set(ROBUSTNESS_SANITIZED $<IF:$<BOOL:${RAYTRACER_SANITIZE}>,--sanitized,--not-sanitized>)

# ---- The executable on bad input -------------------------------------------------------------
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
    "${ROBUSTNESS_DIR}/cases.py" "${ROBUSTNESS_DIR}/run_case.py")
execute_process(
    COMMAND "${Python3_EXECUTABLE}" "${ROBUSTNESS_DIR}/run_case.py" --list
    OUTPUT_VARIABLE robustness_cases
    RESULT_VARIABLE robustness_list_result
    OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT robustness_list_result EQUAL 0)
    message(FATAL_ERROR "tests/robustness/run_case.py --list failed (${robustness_list_result})")
endif()
string(REPLACE "\n" ";" robustness_cases "${robustness_cases}")

# Runs a program as on a file system without O_TMPFILE and RENAME_EXCHANGE (a seccomp
# filter), for the cases of the named-temporary fallback.
add_executable(without_tmpfile "${ROBUSTNESS_DIR}/without_tmpfile.cpp")
target_compile_options(without_tmpfile PRIVATE -Wall -Wextra)

foreach(case IN LISTS robustness_cases)
    add_test(NAME robustness.${case}
        COMMAND "${Python3_EXECUTABLE}" "${ROBUSTNESS_DIR}/run_case.py"
                --raytracer "$<TARGET_FILE:raytracer>"
                --without-tmpfile "$<TARGET_FILE:without_tmpfile>"
                --work "${ROBUSTNESS_WORK}"
                ${ROBUSTNESS_SANITIZED}
                --case ${case})
    # The driver enforces each case's own limit (10 s unless the case says otherwise); this
    # is the backstop should the driver itself hang.
    set_tests_properties(robustness.${case} PROPERTIES
        TIMEOUT 120
        SKIP_RETURN_CODE 77
        LABELS "robustness")
endforeach()

# The cases that mount a tmpfs, send signals to a long render or read 16 MB inputs run alone,
# so their time limits mean something on a small machine (the table marks them serial).
execute_process(
    COMMAND "${Python3_EXECUTABLE}" "${ROBUSTNESS_DIR}/run_case.py" --list-serial
    OUTPUT_VARIABLE robustness_serial_cases
    OUTPUT_STRIP_TRAILING_WHITESPACE)
string(REPLACE "\n" ";" robustness_serial_cases "${robustness_serial_cases}")
foreach(case IN LISTS robustness_serial_cases)
    set_tests_properties(robustness.${case} PROPERTIES RUN_SERIAL TRUE)
endforeach()

# ERRORS.md is generated from the same table; this keeps the two from drifting apart.
add_test(NAME robustness.errors_md_up_to_date
    COMMAND "${Python3_EXECUTABLE}" "${ROBUSTNESS_DIR}/run_case.py"
            --check-markdown "${ROBUSTNESS_DIR}/ERRORS.md")
set_tests_properties(robustness.errors_md_up_to_date PROPERTIES LABELS "robustness")

# ---- Fuzz targets ----------------------------------------------------------------------------
# Each target is built twice:
#  - always, as <target>_replay: the target's LLVMFuzzerTestOneInput plus replay_main.cpp, linked
#    with the ordinary raytracer_core (any compiler). ctest replays the seed corpus, the project's
#    and the course's scenes, and every past finding through it;
#  - with RAYTRACER_FUZZ=ON (clang only), as the libFuzzer binary <target>, linked with a copy of
#    the core compiled with coverage instrumentation (-fsanitize=fuzzer-no-link) so the fuzzer
#    sees the parser's and the renderer's branches, not only the harness's.
set(FUZZ_DIR "${ROBUSTNESS_DIR}/fuzz")
set(FUZZ_TARGETS fuzz_scene_parser fuzz_command_line)

foreach(target IN LISTS FUZZ_TARGETS)
    add_executable(${target}_replay "${FUZZ_DIR}/${target}.cpp" "${FUZZ_DIR}/replay_main.cpp")
    target_link_libraries(${target}_replay PRIVATE raytracer_core)
    target_compile_options(${target}_replay PRIVATE -Wall -Wextra -Wpedantic)
endforeach()

set(shared_scenes "")
foreach(n RANGE 1 7)
    set(scene "${RAYTRACER_SHARED_DIR}/conformance/assignment1/scene1_0${n}.txt")
    if(EXISTS "${scene}")
        list(APPEND shared_scenes "${scene}")
    endif()
endforeach()

add_test(NAME robustness.fuzz_replay.scene_parser
    COMMAND fuzz_scene_parser_replay
            "${FUZZ_DIR}/corpus_scene"
            "${FUZZ_DIR}/regressions/scene_parser"
            "${PROJECT_SOURCE_DIR}/scenes"
            ${shared_scenes})
add_test(NAME robustness.fuzz_replay.command_line
    COMMAND fuzz_command_line_replay
            "${FUZZ_DIR}/corpus_command_line"
            "${FUZZ_DIR}/regressions/command_line")
set_tests_properties(robustness.fuzz_replay.scene_parser robustness.fuzz_replay.command_line
    PROPERTIES TIMEOUT 300 LABELS "robustness;fuzz")

if(RAYTRACER_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
        message(FATAL_ERROR "RAYTRACER_FUZZ=ON needs clang (libFuzzer): configure with "
                            "CC=clang CXX=clang++ (see tools/ci-fuzz)")
    endif()

    # The core's sources, from the core target itself so the two lists cannot drift apart.
    get_target_property(core_sources raytracer_core SOURCES)
    get_target_property(core_source_dir raytracer_core SOURCE_DIR)
    set(core_fuzz_sources "")
    foreach(source IN LISTS core_sources)
        if(IS_ABSOLUTE "${source}")
            list(APPEND core_fuzz_sources "${source}")
        else()
            list(APPEND core_fuzz_sources "${core_source_dir}/${source}")
        endif()
    endforeach()

    add_library(raytracer_core_fuzz STATIC ${core_fuzz_sources})
    target_include_directories(raytracer_core_fuzz PUBLIC "${PROJECT_SOURCE_DIR}/include")
    # And its libraries, from the core target too (MPFR came after this list was written).
    get_target_property(core_libraries raytracer_core LINK_LIBRARIES)
    target_link_libraries(raytracer_core_fuzz PUBLIC ${core_libraries})
    # The core's own definitions (the module's name and place, the versions -version prints).
    get_target_property(core_definitions raytracer_core COMPILE_DEFINITIONS)
    target_compile_definitions(raytracer_core_fuzz PRIVATE ${core_definitions})
    target_compile_options(raytracer_core_fuzz PRIVATE -fsanitize=fuzzer-no-link -ffp-contract=off -fno-math-errno)

    foreach(target IN LISTS FUZZ_TARGETS)
        add_executable(${target} "${FUZZ_DIR}/${target}.cpp")
        target_link_libraries(${target} PRIVATE raytracer_core_fuzz)
        target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link -Wall -Wextra)
        target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    endforeach()

endif()
