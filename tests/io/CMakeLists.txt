# glTF io tests, and the Khronos glTF-Validator run over every file they (and the CLI tests in
# tests/cli) write. The ctest fixtures:
#   gltf_out_clean  empties ${SUBDIVKIT_GLTF_OUT} first (setup of the writers)
#   gltf_out        the writers (subdivkit_test(... GLTF_OUT): io_test, cli_test, ...);
#                   gltf_validate requires it, so it runs last and `ctest -R gltf_validate`
#                   alone runs the writers first.

add_test(NAME gltf_out_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${SUBDIVKIT_GLTF_OUT})
set_tests_properties(gltf_out_clean PROPERTIES FIXTURES_SETUP gltf_out_clean)

subdivkit_test(io_test SOURCES gltf_test.cpp gltf_scene_test.cpp gltf_material_test.cpp gltf_scan_test.cpp
               gltf_stream_test.cpp
               DEPS subdivkit::io subdivkit::shapes subdivkit::subdiv subdivkit::normals vendor::json
               DEFINITIONS SUBDIVKIT_VERSION="${PROJECT_VERSION}" GLTF_OUT)

# Scene export: writes its glTF files into ${SUBDIVKIT_GLTF_OUT}/scene_export for the validator.
subdivkit_test(scene_export_test SOURCES scene_export_test.cpp
               DEPS subdivkit::render subdivkit::io vendor::json vendor::glm GLTF_OUT)

# Fails (never skips) when node or the validator is missing: tools/setup.sh installs both.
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
subdivkit_cli_test(bad_input_test SOURCES bad_input_test.cpp
                   DEPS subdivkit::io subdivkit::scene vendor::json)

# The Khronos sample models (tests/data/khronos) against three.js's GLTFLoader in Node
# (tools/three_reference.mjs; tools/setup.sh --tests installs three). Fails, never skips,
# without node. It writes `subdivide` outputs under SUBDIVKIT_GLTF_OUT, which gltf_validate
# checks.
subdivkit_cli_test(khronos_test SOURCES khronos_test.cpp
                   DEPS subdivkit::io subdivkit::raster subdivkit::render vendor::json vendor::glm
                   GLTF_OUT NODE)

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
