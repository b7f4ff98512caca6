cmake_minimum_required(VERSION 3.25)
project(subdivkit VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Mesh subdivision, normals, glTF export and software rendering")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# What to build. The library modules and the CLI are always built; the rest is opt-out for a
# developer checkout and opt-in when subdivkit is a subproject. tools/setup.sh builds only the
# CLI and the Python module (the main job); tools/run-tests.sh turns the rest on.
option(SUBDIVKIT_BUILD_TESTS "Build the GoogleTest suites and register them with ctest" ${PROJECT_IS_TOP_LEVEL})
option(SUBDIVKIT_BUILD_BENCH "Build the Google Benchmark suites (and a ctest smoke run of each)" ${PROJECT_IS_TOP_LEVEL})
option(SUBDIVKIT_BUILD_PYTHON "Build the pybind11 module (against /usr/bin/python3)" OFF)
option(SUBDIVKIT_PACKAGE_TESTS "Register the install, consumer, Python-install and .deb tests" OFF)
option(SUBDIVKIT_WERROR "Treat warnings on our own targets as errors" OFF)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(SubdivkitDependencies)   # every vendor target, aliased once
include(SubdivkitWarnings)       # subdivkit_target_warnings(<target>)
include(SubdivkitModule)         # subdivkit_module(<name> ...)
include(SubdivkitSanitize)       # SUBDIVKIT_SANITIZE (ASan+UBSan), SUBDIVKIT_FUZZ (libFuzzer)

# subdivkit/version.h, generated into the build tree and installed beside the headers.
configure_file(cmake/version.h.in ${PROJECT_BINARY_DIR}/include/subdivkit/version.h @ONLY)

# Run-time data of the CLI, laid out in the build tree as it is installed (share/subdivkit next
# to bin/), so the binary finds it relative to itself in both places and bakes in no path.
set(SUBDIVKIT_DATA_DIR ${CMAKE_INSTALL_DATADIR}/subdivkit)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/${SUBDIVKIT_DATA_DIR})
configure_file(tools/plot_compare.py ${PROJECT_BINARY_DIR}/${SUBDIVKIT_DATA_DIR}/plot_compare.py COPYONLY)
install(FILES tools/plot_compare.py DESTINATION ${SUBDIVKIT_DATA_DIR} COMPONENT runtime)
install(DIRECTORY data/scenes DESTINATION ${SUBDIVKIT_DATA_DIR} COMPONENT runtime)

if(SUBDIVKIT_BUILD_TESTS OR SUBDIVKIT_BUILD_BENCH OR SUBDIVKIT_PACKAGE_TESTS OR SUBDIVKIT_BUILD_PYTHON)
  enable_testing()
endif()

add_subdirectory(lib)
add_subdirectory(apps)

if(SUBDIVKIT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SUBDIVKIT_BUILD_BENCH)
  if(NOT SUBDIVKIT_BUILD_TESTS)
    add_subdirectory(tests/gl_reference)  # the OpenGL reference the llvmpipe benchmark draws with
  endif()
  add_subdirectory(tests/bench)
endif()

if(SUBDIVKIT_BUILD_PYTHON)
  add_subdirectory(python_bindings)
endif()

include(SubdivkitInstall)        # install rules, the exported CMake package and the .deb

if(SUBDIVKIT_PACKAGE_TESTS)
  add_subdirectory(tests/package)
endif()
