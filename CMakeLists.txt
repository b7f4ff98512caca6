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

option(SUBDIVKIT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SUBDIVKIT_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(SUBDIVKIT_BUILD_PYTHON "Build the pybind11 module (against /usr/bin/python3)" OFF)
option(SUBDIVKIT_WERROR "Treat warnings on our own targets as errors" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(SubdivkitDependencies)   # every vendor target, aliased once
include(SubdivkitWarnings)       # subdivkit_target_warnings(<target>)
include(SubdivkitModule)         # subdivkit_module(<name> ...)
include(SubdivkitSanitize)       # SUBDIVKIT_SANITIZE (ASan+UBSan), SUBDIVKIT_FUZZ (libFuzzer)

add_subdirectory(lib)
add_subdirectory(apps)

if(SUBDIVKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(SUBDIVKIT_BUILD_PYTHON)
  add_subdirectory(python_bindings)
endif()
