# The manual page: raytracer.1.in with the version filled in, compressed as Debian installs
# manual pages, into <prefix>/share/man/man1.
configure_file(raytracer.1.in ${CMAKE_CURRENT_BINARY_DIR}/raytracer.1 @ONLY)
add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/raytracer.1.gz
    # -n: no name or time stamp inside, so the same page gives the same package.
    COMMAND gzip -9nc ${CMAKE_CURRENT_BINARY_DIR}/raytracer.1 > ${CMAKE_CURRENT_BINARY_DIR}/raytracer.1.gz
    DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/raytracer.1
    VERBATIM)
add_custom_target(manpage ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/raytracer.1.gz)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/raytracer.1.gz DESTINATION share/man/man1)
