# End-to-end tests of the subdivkit executable: they run it as a child process and read its
# files back with the io module. Their glTF output goes to ${SUBDIVKIT_GLTF_OUT}/cli, which
# the gltf_validate test (tests/io) checks after them.
# progress.cpp: the CLI's progress line, unit-tested here (it prints only on a terminal).
subdivkit_cli_test(cli_test SOURCES cli_test.cpp ${PROJECT_SOURCE_DIR}/apps/subdivkit/progress.cpp
                   DEPS subdivkit::io subdivkit::raster subdivkit::sphere vendor::fmt util GLTF_OUT
                   DEFINITIONS SUBDIVKIT_VERSION="${PROJECT_VERSION}"
                               SUBDIVKIT_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
target_include_directories(cli_test PRIVATE ${PROJECT_SOURCE_DIR}/apps/subdivkit)

# The stress command and clean interruption, end to end.
subdivkit_cli_test(stress_cli_test SOURCES stress_cli_test.cpp DEPS subdivkit::io vendor::json)
