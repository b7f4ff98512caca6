# Installs what a consumer of subdivkit needs and exports it as a CMake package:
#   <prefix>/lib/libsubdivkit_<module>.a        every library module
#   <prefix>/include/subdivkit/<module>/*.h      their headers, and the generated version.h
#   <prefix>/lib/cmake/subdivkit/                subdivkitConfig.cmake (+ version, targets)
#   <prefix>/bin/subdivkit                       the command-line tool
#   <prefix>/share/subdivkit/                    its run-time data (found relative to bin/)
#   <prefix>/${SUBDIVKIT_PYTHON_INSTALL_DIR}/subdivkit/   the Python package (component python)
# A consumer writes find_package(subdivkit REQUIRED) and links subdivkit::<module>, or
# subdivkit::subdivkit for everything.
include(CMakePackageConfigHelpers)

get_property(_modules GLOBAL PROPERTY SUBDIVKIT_MODULES)

# One target for everything.
add_library(subdivkit_all INTERFACE)
target_link_libraries(subdivkit_all INTERFACE ${_modules})
set_target_properties(subdivkit_all PROPERTIES EXPORT_NAME subdivkit)
add_library(subdivkit::subdivkit ALIAS subdivkit_all)

install(TARGETS ${_modules} subdivkit_all EXPORT subdivkitTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib/subdivkit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        COMPONENT development FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/include/subdivkit/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/subdivkit COMPONENT development)

set(_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/subdivkit)
install(EXPORT subdivkitTargets NAMESPACE subdivkit:: DESTINATION ${_cmake_dir}
        COMPONENT development)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/subdivkitConfig.cmake.in
        ${PROJECT_BINARY_DIR}/cmake/subdivkitConfig.cmake INSTALL_DESTINATION ${_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/subdivkitConfigVersion.cmake
        VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/subdivkitConfig.cmake
              ${PROJECT_BINARY_DIR}/cmake/subdivkitConfigVersion.cmake
        DESTINATION ${_cmake_dir} COMPONENT development)

# The Debian package: everything above in one subdivkit_<version>_amd64.deb, its dependencies
# computed by dpkg-shlibdeps from the libraries the CLI and the Python module link.
set(CPACK_PACKAGE_NAME subdivkit)
set(CPACK_PACKAGE_VENDOR "subdivkit developers")
set(CPACK_PACKAGE_CONTACT "subdivkit developers <subdivkit@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL OFF)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)           # subdivkit_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The static archives and headers also need these at the consumer's build (not shlib deps).
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libopenmesh-dev, libglm-dev, python3-numpy")
set(CPACK_OUTPUT_FILE_PREFIX ${PROJECT_BINARY_DIR}/package)
include(CPack)
