# Installing: into a temporary prefix with cmake --install, and as a Debian package with cpack.
# Both use the installed copy as a user would (a PNG through the module, -version, the manual
# page), with nothing of the build tree on any path.
set(install_scene ${PROJECT_SOURCE_DIR}/scenes/nested_groups.txt)
add_test(NAME install.prefix
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_install.py
                 --cmake ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR}
                 --static-runtime $<BOOL:${RAYTRACER_LINKS_RUNTIME_STATICALLY}>
                 --imgcompare $<TARGET_FILE:imgcompare> --scene ${install_scene})
add_test(NAME install.debian_package
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_package.py
                 --cpack ${CMAKE_CPACK_COMMAND} --build ${PROJECT_BINARY_DIR}
                 --static-runtime $<BOOL:${RAYTRACER_LINKS_RUNTIME_STATICALLY}>
                 --imgcompare $<TARGET_FILE:imgcompare> --scene ${install_scene})
# One at a time: both install the same build tree's files.
set_tests_properties(install.prefix install.debian_package PROPERTIES
    LABELS "install" TIMEOUT 300 RESOURCE_LOCK build_tree_install)
