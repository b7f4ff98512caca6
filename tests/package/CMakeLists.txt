# The toolkit as others consume it: installed into a temporary prefix (never the build tree), a
# separate project built against it with find_package(subdivkit), the Python package installed
# into a venv by pip, and the .deb unpacked and run. Each step's output passes the Khronos
# glTF-Validator. tests/package/package_test.sh does the work; the steps share a work folder and
# run in order through ctest fixtures.
set(_work ${PROJECT_BINARY_DIR}/tests/package)
set(_script ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh)
set(_env "SUBDIVKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "SUBDIVKIT_BUILD_DIR=${PROJECT_BINARY_DIR}"
         "SUBDIVKIT_PACKAGE_WORK=${_work}" "CMAKE_COMMAND=${CMAKE_COMMAND}"
         "CPACK_COMMAND=${CMAKE_CPACK_COMMAND}")

foreach(step install consumer python_venv deb relocatable)
  add_test(NAME package.${step} COMMAND bash ${_script} ${step})
  set_tests_properties(package.${step} PROPERTIES ENVIRONMENT "${_env}" TIMEOUT 600
                       RESOURCE_LOCK package_work)
endforeach()
set_tests_properties(package.install PROPERTIES FIXTURES_SETUP package_prefix)
set_tests_properties(package.consumer package.relocatable PROPERTIES FIXTURES_REQUIRED package_prefix)
