# End-to-end tests of the subdivkit executable: they run it as a child process and read its
# files back with the io module. Their glTF output goes to ${SUBDIVKIT_GLTF_OUT}/cli, which
# the gltf_validate test (tests/io) checks after them.
# progress.cpp: the CLI's progress line, unit-tested here (it prints only on a terminal).
add_executable(cli_test cli_test.cpp ${PROJECT_SOURCE_DIR}/apps/subdivkit/progress.cpp)
target_include_directories(cli_test PRIVATE ${PROJECT_SOURCE_DIR}/apps/subdivkit)
target_link_libraries(cli_test PRIVATE subdivkit::io subdivkit::raster vendor::fmt util
                      subdivkit_test_support GTest::gtest_main)
target_compile_definitions(cli_test PRIVATE SUBDIVKIT_GLTF_OUT="${SUBDIVKIT_GLTF_OUT}"
                           SUBDIVKIT_EXE="$<TARGET_FILE:subdivkit_cli>"
                           SUBDIVKIT_VERSION="${PROJECT_VERSION}"
                           SUBDIVKIT_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_test subdivkit_cli)
subdivkit_target_warnings(cli_test)
gtest_discover_tests(cli_test DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
                     PROPERTIES TIMEOUT 300 ENVIRONMENT "SUBDIVKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                                FIXTURES_SETUP gltf_out FIXTURES_REQUIRED gltf_out_clean)

# The stress command and clean interruption, end to end.
add_executable(stress_cli_test stress_cli_test.cpp)
target_link_libraries(stress_cli_test PRIVATE subdivkit::io vendor::json subdivkit_test_support
                      GTest::gtest_main)
target_compile_definitions(stress_cli_test PRIVATE SUBDIVKIT_EXE="$<TARGET_FILE:subdivkit_cli>")
add_dependencies(stress_cli_test subdivkit_cli)
subdivkit_target_warnings(stress_cli_test)
gtest_discover_tests(stress_cli_test DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
                     PROPERTIES TIMEOUT 300 ENVIRONMENT "SUBDIVKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
