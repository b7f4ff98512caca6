# The pybind11 module `subdivkit`, built against Debian's /usr/bin/python3.
#
# The build assembles an importable package in <build>/python/subdivkit/: the pure-Python files
# of python_bindings/subdivkit/ are copied there and the extension `_core` is linked next to
# them, so `PYTHONPATH=<build>/python /usr/bin/python3 -c "import subdivkit"` works. Installed
# (component python) into <prefix>/${SUBDIVKIT_PYTHON_INSTALL_DIR}/subdivkit, Debian's layout;
# `pip install --no-build-isolation .` at the top of the tree installs it through setup.py.
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

set(SUBDIVKIT_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
set(package_dir ${SUBDIVKIT_PYTHON_DIR}/subdivkit)

# Library modules are bound as colleagues add them; each binding file is compiled only when its
# module's target exists, and module.cpp learns which ones through SUBDIVKIT_PY_HAVE_<MODULE>.
set(sources src/module.cpp src/arrays.cpp src/bind_core.cpp src/bind_shapes.cpp
            src/bind_subdiv.cpp src/bind_normals.cpp src/bind_sphere.cpp)
set(deps subdivkit::core subdivkit::shapes subdivkit::subdiv subdivkit::normals subdivkit::sphere)
set(have)
set(bound)
foreach(module io metrics raster sweep compare stress view)
  if(module STREQUAL "view" AND NOT "raster" IN_LIST bound)
    continue()  # adaptive_sphere() takes a scene as render() does
  endif()
  if(module STREQUAL "raster" AND NOT "io" IN_LIST bound)
    continue()  # render() also reads glTF files
  endif()
  if(module STREQUAL "compare" AND NOT "raster" IN_LIST bound)
    continue()  # contact sheets are images
  endif()
  if(TARGET subdivkit::${module} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/bind_${module}.cpp)
    list(APPEND sources src/bind_${module}.cpp)
    list(APPEND deps subdivkit::${module})
    if(module STREQUAL "raster")
      list(APPEND deps subdivkit::render)  # render() dispatches on the scene's method
    endif()
    if(module STREQUAL "io")
      list(APPEND deps subdivkit::convert)  # subdivide_model(), what `subdivkit subdivide` runs
    endif()
    string(TOUPPER ${module} upper)
    list(APPEND have SUBDIVKIT_PY_HAVE_${upper}=1)
    list(APPEND bound ${module})
  endif()
endforeach()

pybind11_add_module(subdivkit_python MODULE NO_EXTRAS ${sources})
target_link_libraries(subdivkit_python PRIVATE ${deps})
target_compile_definitions(subdivkit_python PRIVATE ${have})
set_target_properties(subdivkit_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})
subdivkit_target_warnings(subdivkit_python)

# The pure-Python part of the package, copied on every build in which it changed.
set(package_files __init__.py _core.pyi py.typed sweep.py)
set(copied)
foreach(file ${package_files})
  add_custom_command(OUTPUT ${package_dir}/${file}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different
                             ${CMAKE_CURRENT_SOURCE_DIR}/subdivkit/${file} ${package_dir}/${file}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/subdivkit/${file}
                     COMMENT "Copying subdivkit/${file} into ${package_dir}")
  list(APPEND copied ${package_dir}/${file})
endforeach()
add_custom_target(subdivkit_python_package ALL DEPENDS ${copied})
add_dependencies(subdivkit_python subdivkit_python_package)

set(SUBDIVKIT_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where the Python package is installed, relative to the prefix (Debian's layout)")
install(TARGETS subdivkit_python LIBRARY DESTINATION ${SUBDIVKIT_PYTHON_INSTALL_DIR}/subdivkit
        COMPONENT python)
list(TRANSFORM package_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/subdivkit/ OUTPUT_VARIABLE _py_sources)
install(FILES ${_py_sources} DESTINATION ${SUBDIVKIT_PYTHON_INSTALL_DIR}/subdivkit COMPONENT python)

# pytest, one ctest entry per test file, run with Debian's interpreter against the built package.
# ctest fails any non-zero exit status, so pytest's 5 ("no tests collected") is a failure too.
option(SUBDIVKIT_PYTHON_TESTS "Register the pytest suites with ctest" ON)
if(SUBDIVKIT_PYTHON_TESTS)
  set(py_tests test_arrays test_sphere test_subdivide test_normals test_errors)
  foreach(module io metrics raster compare stress sweep view)
    if(module IN_LIST bound AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${module}.py)
      list(APPEND py_tests test_${module})
    endif()
  endforeach()
  set(py_env "PYTHONPATH=${SUBDIVKIT_PYTHON_DIR}" "SUBDIVKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
             "PYTHONDONTWRITEBYTECODE=1")
  if(TARGET subdivkit_cli)
    list(APPEND py_env "SUBDIVKIT_CLI=$<TARGET_FILE:subdivkit_cli>")
  endif()
  foreach(test ${py_tests})
    add_test(NAME python.${test}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests/${test}.py
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python.${test} PROPERTIES ENVIRONMENT "${py_env}" TIMEOUT 300)
  endforeach()
endif()
