# End-to-end tests of the subdivkit executable: they run it as a child process and read its
# files back with the io module. Their glTF output goes to ${SUBDIVKIT_GLTF_OUT}/cli, which
# the gltf_validate test (tests/io) checks after them.
add_executable(cli_test cli_test.cpp)
target_link_libraries(cli_test PRIVATE subdivkit::io subdivkit_test_support GTest::gtest_main)
target_compile_definitions(cli_test PRIVATE SUBDIVKIT_GLTF_OUT="${SUBDIVKIT_GLTF_OUT}"
                           SUBDIVKIT_EXE="$<TARGET_FILE:subdivkit_cli>"
                           SUBDIVKIT_VERSION="${PROJECT_VERSION}")
add_dependencies(cli_test subdivkit_cli)
subdivkit_target_warnings(cli_test)
gtest_discover_tests(cli_test DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
                     PROPERTIES TIMEOUT 300 ENVIRONMENT "SUBDIVKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                                FIXTURES_SETUP gltf_out FIXTURES_REQUIRED gltf_out_clean)
