# glTF io tests, and the Khronos glTF-Validator run over every file they (and the CLI tests in
# tests/cli) write. Registered like subdivkit_test(), plus ctest fixtures:
#   gltf_out_clean  empties ${SUBDIVKIT_GLTF_OUT} first (setup of the writers)
#   gltf_out        the writers (io_test, cli_test); gltf_validate requires it, so it runs last
#                   and `ctest -R gltf_validate` alone runs the writers first.
set(SUBDIVKIT_GLTF_OUT ${PROJECT_BINARY_DIR}/tests/gltf_out CACHE INTERNAL
    "Folder for the glTF files the tests write and the validator checks")

add_test(NAME gltf_out_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${SUBDIVKIT_GLTF_OUT})
set_tests_properties(gltf_out_clean PROPERTIES FIXTURES_SETUP gltf_out_clean)

add_executable(io_test gltf_test.cpp gltf_scene_test.cpp gltf_material_test.cpp)
target_link_libraries(io_test PRIVATE subdivkit::io subdivkit::shapes subdivkit::subdiv
                      subdivkit::normals vendor::json subdivkit_test_support GTest::gtest_main)
target_compile_definitions(io_test PRIVATE SUBDIVKIT_GLTF_OUT="${SUBDIVKIT_GLTF_OUT}"
                           SUBDIVKIT_VERSION="${PROJECT_VERSION}")
subdivkit_target_warnings(io_test)
gtest_discover_tests(io_test DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
                     PROPERTIES TIMEOUT 300 ENVIRONMENT "SUBDIVKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                                FIXTURES_SETUP gltf_out FIXTURES_REQUIRED gltf_out_clean)

# Scene export: writes its glTF files into ${SUBDIVKIT_GLTF_OUT}/scene_export for the validator.
add_executable(scene_export_test scene_export_test.cpp)
target_link_libraries(scene_export_test PRIVATE subdivkit::render subdivkit::io vendor::json vendor::glm
                      subdivkit_test_support GTest::gtest_main)
target_compile_definitions(scene_export_test PRIVATE SUBDIVKIT_GLTF_OUT="${SUBDIVKIT_GLTF_OUT}")
subdivkit_target_warnings(scene_export_test)
gtest_discover_tests(scene_export_test DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
                     PROPERTIES TIMEOUT 300 ENVIRONMENT "SUBDIVKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                                FIXTURES_SETUP gltf_out FIXTURES_REQUIRED gltf_out_clean)

# Fails (never skips) when node or the validator is missing: tools/setup.sh installs both.
find_program(SUBDIVKIT_NODE node)
if(SUBDIVKIT_NODE)
  add_test(NAME gltf_validate
           COMMAND ${SUBDIVKIT_NODE} ${PROJECT_SOURCE_DIR}/tools/gltf_validate.mjs ${SUBDIVKIT_GLTF_OUT})
  # The validator must catch a broken file, or a passing run would prove nothing.
  add_test(NAME gltf_validate_catches_errors
           COMMAND ${SUBDIVKIT_NODE} ${PROJECT_SOURCE_DIR}/tools/gltf_validate.mjs
                   ${PROJECT_SOURCE_DIR}/tests/io/data/bad_max.gltf)
  set_tests_properties(gltf_validate_catches_errors PROPERTIES
                       PASS_REGULAR_EXPRESSION "FAIL .*ACCESSOR_MAX_MISMATCH")
else()
  add_test(NAME gltf_validate
           COMMAND sh -c "echo 'gltf_validate: node is not installed; run tools/setup.sh (Debian package nodejs, then npm install in tools/)' >&2; exit 1")
endif()
set_tests_properties(gltf_validate PROPERTIES FIXTURES_REQUIRED gltf_out)

# The bad-input corpus (tests/data/bad) fed to the importer, the scene reader and the CLI.
add_executable(bad_input_test bad_input_test.cpp)
target_link_libraries(bad_input_test PRIVATE subdivkit::io subdivkit::scene vendor::json
                      subdivkit_test_support GTest::gtest_main)
target_compile_definitions(bad_input_test PRIVATE SUBDIVKIT_EXE="$<TARGET_FILE:subdivkit_cli>")
add_dependencies(bad_input_test subdivkit_cli)
subdivkit_target_warnings(bad_input_test)
gtest_discover_tests(bad_input_test DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
                     PROPERTIES TIMEOUT 300 ENVIRONMENT "SUBDIVKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# The Khronos sample models (tests/data/khronos) against three.js's GLTFLoader in Node
# (tools/three_reference.mjs; tools/setup.sh --tests installs three). Fails, never skips,
# without node.
add_executable(khronos_test khronos_test.cpp)
target_link_libraries(khronos_test PRIVATE subdivkit::io subdivkit::raster subdivkit::render vendor::json vendor::glm
                      subdivkit_test_support GTest::gtest_main)
target_compile_definitions(khronos_test PRIVATE
                           SUBDIVKIT_NODE_EXE="$<IF:$<BOOL:${SUBDIVKIT_NODE}>,${SUBDIVKIT_NODE},node>"
                           SUBDIVKIT_EXE="$<TARGET_FILE:subdivkit_cli>"
                           SUBDIVKIT_GLTF_OUT="${SUBDIVKIT_GLTF_OUT}")
add_dependencies(khronos_test subdivkit_cli)
subdivkit_target_warnings(khronos_test)
# It writes `subdivide` outputs under SUBDIVKIT_GLTF_OUT, which gltf_validate checks.
gtest_discover_tests(khronos_test DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
                     PROPERTIES TIMEOUT 300 ENVIRONMENT "SUBDIVKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                                FIXTURES_SETUP gltf_out FIXTURES_REQUIRED gltf_out_clean)

# three.js (npm, tools/package-lock.json) in headless Chromium (Debian's chromium, WebGL 2 on
# SwiftShader) renders a scene's glTF export; tools/threejs_compare.py checks silhouette, light
# direction and highlight peak/position/size against our render of the same file. About 8 s
# each: Chromium's start and SwiftShader's shader compiles, not our code. The control renders
# the materials of the old mapping and must fail on the highlight.
find_program(SUBDIVKIT_CHROMIUM chromium)
if(SUBDIVKIT_NODE AND SUBDIVKIT_CHROMIUM)
  add_test(NAME threejs_compare
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/threejs_compare.py
                   --exe $<TARGET_FILE:subdivkit_cli> --scene ${PROJECT_SOURCE_DIR}/tests/threejs/sphere.json
                   --workdir ${PROJECT_BINARY_DIR}/tests/threejs/compare)
  add_test(NAME threejs_compare_catches_old_mapping
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/threejs_compare.py
                   --exe $<TARGET_FILE:subdivkit_cli> --scene ${PROJECT_SOURCE_DIR}/tests/threejs/sphere.json
                   --workdir ${PROJECT_BINARY_DIR}/tests/threejs/control --control old-mapping)
  set_tests_properties(threejs_compare_catches_old_mapping PROPERTIES
                       PASS_REGULAR_EXPRESSION "FAIL peak ratio 0\\.[0-4]")
  set_tests_properties(threejs_compare threejs_compare_catches_old_mapping PROPERTIES TIMEOUT 120)
else()
  add_test(NAME threejs_compare
           COMMAND sh -c "echo 'threejs_compare: node or chromium is not installed; run tools/setup.sh --tests' >&2; exit 1")
endif()
