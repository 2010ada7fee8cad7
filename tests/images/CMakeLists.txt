# Image tests: every render is compared with an image made by the independent exact
# reference renderer (tests/reference/), or with the course's published sample results.
set(check ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_render.py
    --raytracer $<TARGET_FILE:raytracer> --imgcompare $<TARGET_FILE:imgcompare>)
set(refs ${PROJECT_SOURCE_DIR}/reference_images)

# One test per line "file.txt W H dmin dmax" of a manifest.
function(add_manifest_tests prefix manifest scene_dir ref_dir)
    if(NOT EXISTS ${manifest})
        message(WARNING "no ${manifest}: no ${prefix} image tests")
        return()
    endif()
    file(STRINGS ${manifest} lines)
    foreach(line IN LISTS lines)
        string(STRIP "${line}" line)
        if(line STREQUAL "" OR line MATCHES "^#")
            continue()
        endif()
        separate_arguments(fields UNIX_COMMAND "${line}")
        list(GET fields 0 file)
        list(GET fields 1 w)
        list(GET fields 2 h)
        list(GET fields 3 dmin)
        list(GET fields 4 dmax)
        get_filename_component(name ${file} NAME_WE)
        add_test(NAME ${prefix}.${name}
                 COMMAND ${check} --scene ${scene_dir}/${file} --size ${w} ${h} --depth ${dmin} ${dmax}
                         --ref-color ${ref_dir}/${name}.tga --ref-depth ${ref_dir}/${name}_depth.tga)
    endforeach()
endfunction()

add_manifest_tests(images.scenes ${PROJECT_SOURCE_DIR}/scenes/manifest.txt
                   ${PROJECT_SOURCE_DIR}/scenes ${refs})
add_manifest_tests(images.stress ${PROJECT_SOURCE_DIR}/tests/stress/scenes/manifest.txt
                   ${PROJECT_SOURCE_DIR}/tests/stress/scenes ${refs}/stress)

# Conformance with the course: the seven seed commands against the published sample results.
# Those are wrong at some pixels (their README lists how many); an exact renderer differs
# from them at exactly those counts.
set(conformance ${RAYTRACER_SHARED_DIR}/conformance/assignment1)
if(EXISTS ${conformance}/commands.txt)
    set(sample_color_errors 0 0 0 0 0 0 0)
    set(sample_depth_errors 8 16 0 16 14 0 0)
    file(STRINGS ${conformance}/commands.txt commands)
    set(n 0)
    foreach(command IN LISTS commands)
        separate_arguments(args UNIX_COMMAND "${command}")
        # raytracer -input S -size W H -output O -depth DMIN DMAX D
        list(GET args 2 scene)
        list(GET args 4 w)
        list(GET args 5 h)
        list(GET args 7 out)
        list(GET args 9 dmin)
        list(GET args 10 dmax)
        list(GET args 11 depth)
        list(GET sample_color_errors ${n} ce)
        list(GET sample_depth_errors ${n} de)
        get_filename_component(name ${scene} NAME_WE)
        add_test(NAME images.conformance.${name}_samples
                 COMMAND ${check} --scene ${conformance}/${scene} --size ${w} ${h} --depth ${dmin} ${dmax}
                         --ref-color ${conformance}/${out} --ref-depth ${conformance}/${depth}
                         --expect-color ${ce} --expect-depth ${de})
        # Against the reference renderer: at 200x200 this proves the sample results are wrong
        # exactly where their README says and nowhere else; at other sizes, one of them not
        # square, that the conventions hold beyond the course's size.
        foreach(size 200x200 300x300 160x90)
            string(REPLACE "x" ";" wh ${size})
            list(GET wh 0 sw)
            list(GET wh 1 sh)
            add_test(NAME images.conformance.${name}_${size}
                     COMMAND ${check} --scene ${conformance}/${scene} --size ${sw} ${sh} --depth ${dmin} ${dmax}
                             --ref-color ${refs}/conformance/${name}_${size}.tga
                             --ref-depth ${refs}/conformance/${name}_${size}_depth.tga)
        endforeach()
        math(EXPR n "${n} + 1")
    endforeach()
else()
    message(WARNING "no ${conformance}/commands.txt: set RAYTRACER_SHARED_DIR; no conformance tests")
endif()

# The images are the same whatever the thread count, and through OpenImageIO (PNG) the same
# as through our TGA writer.
add_test(NAME images.threads_and_formats
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_invariance.py
                 $<TARGET_FILE:raytracer> $<TARGET_FILE:imgcompare> ${PROJECT_SOURCE_DIR}/scenes)

# The reference renderer's own checks (its exactness against the course's published errors).
add_test(NAME reference.self_test
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/reference/test_reference_renderer.py)
set_tests_properties(reference.self_test PROPERTIES ENVIRONMENT "RAYTRACER_SHARED_DIR=${RAYTRACER_SHARED_DIR}")

# -t: the exact t rounded once to float, one channel Z, +inf on a miss, read back through
# OpenImageIO (imgdump); -diff: counts, largest difference and the picture, against a
# reference in TGA, in PNG and with known pixels changed.
add_test(NAME images.ray_parameter
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_ray_parameter.py
                 $<TARGET_FILE:raytracer> $<TARGET_FILE:imgdump>)
add_test(NAME images.diff
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_diff.py
                 $<TARGET_FILE:raytracer> $<TARGET_FILE:imgdump> ${PROJECT_SOURCE_DIR}/scenes/nested_groups.txt)

# Assignments 2 and 3: every sample command of the course's pages, run as printed, against the
# official images (assignment<N>_expected.txt gives the differing pixels of each); for
# assignment 3 also the three "specular lobe fix" images, the same commands with -specular_fix.
function(add_assignment_tests number)
    set(folder ${RAYTRACER_SHARED_DIR}/conformance/assignment${number})
    if(NOT EXISTS ${folder}/commands.txt)
        message(WARNING "no ${folder}/commands.txt: no assignment-${number} conformance tests")
        return()
    endif()
    file(STRINGS ${folder}/commands.txt commands)
    set(n 0)
    foreach(command IN LISTS commands)
        if(command STREQUAL "")
            continue()
        endif()
        math(EXPR n "${n} + 1")
        separate_arguments(args UNIX_COMMAND "${command}")
        list(GET args 2 scene)
        get_filename_component(name ${scene} NAME_WE)
        set(run ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_command.py
                --raytracer $<TARGET_FILE:raytracer> --imgcompare $<TARGET_FILE:imgcompare>
                --folder ${folder} --line ${n}
                --expected ${CMAKE_CURRENT_SOURCE_DIR}/assignment${number}_expected.txt)
        add_test(NAME images.assignment${number}.${n}_${name} COMMAND ${run})
        foreach(fixed IN LISTS ARGN)
            if(name MATCHES "^scene${number}_${fixed}_")
                add_test(NAME images.assignment${number}.${n}_${name}_fix
                         COMMAND ${run} --extra=-specular_fix --suffix _fix)
            endif()
        endforeach()
    endforeach()
endfunction()
add_assignment_tests(2)
add_assignment_tests(3 09 10 12)

# The example scenes of scenes/examples/ (assignments 2 and 3, the extra credit) keep parsing
# and rendering, with 1 and 3 threads alike (images byte for byte the same).
file(GLOB example_scenes CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/examples/*.txt)
foreach(scene IN LISTS example_scenes)
    get_filename_component(name ${scene} NAME_WE)
    add_test(NAME images.examples.${name}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_example.py
                     $<TARGET_FILE:raytracer> ${scene})
endforeach()

# The assignment-2 reference renderer's own checks: number types, parser, one exact rule
# per test, its fast path against its all-exact path (about ten seconds).
add_test(NAME reference2.self_test
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/reference/test_reference_renderer2.py)
set_tests_properties(reference2.self_test PROPERTIES
    ENVIRONMENT "RAYTRACER_SHARED_DIR=${RAYTRACER_SHARED_DIR}" TIMEOUT 300)
# The heavy part (about half an hour on one core): every command of the course's assignment-2
# and assignment-3 commands.txt against the official images at the recorded counts, the all-exact path on
# every scene of tests/reference/scenes2/, reference_images/a2/ up to date, and the same
# bytes as reference_renderer.py on every assignment-1 project and stress scene.
option(RAYTRACER_SLOW_REFERENCE_TESTS "Register the slow reference-renderer checks" OFF)
if(RAYTRACER_SLOW_REFERENCE_TESTS)
    add_test(NAME reference2.full
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/reference/test_reference_renderer2.py)
    set_tests_properties(reference2.full PROPERTIES
        ENVIRONMENT "RAYTRACER_SHARED_DIR=${RAYTRACER_SHARED_DIR};RAYTRACER_REF2_FULL=1"
        TIMEOUT 3600 LABELS "slow")
endif()

# Assignment 2 against the independent exact reference renderer, on its own scenes
# (tests/reference/scenes2/): zero tolerance but for the counts reference2_expected.txt states.
set(a2_manifest ${PROJECT_SOURCE_DIR}/tests/reference/scenes2/manifest.txt)
if(EXISTS ${a2_manifest})
    file(STRINGS ${a2_manifest} a2_entries REGEX "^[^#]")
    set(n 0)
    foreach(entry IN LISTS a2_entries)
        math(EXPR n "${n} + 1")
        separate_arguments(fields UNIX_COMMAND "${entry}")
        list(GET fields 0 file)
        list(GET fields 1 w)
        list(GET fields 2 h)
        get_filename_component(stem ${file} NAME_WE)
        add_test(NAME images.reference2.${n}_${stem}_${w}x${h}
                 COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_reference2.py
                         --raytracer $<TARGET_FILE:raytracer> --imgcompare $<TARGET_FILE:imgcompare> --line ${n})
    endforeach()
endif()
