# Numerical stress checks, the stress command, clean interruption, and the bad-input corpus fed
# to the importer, the scene reader and the CLI.
subdivkit_test(stress_test SOURCES stress_test.cpp
               DEPS subdivkit::stress subdivkit::subdiv subdivkit::shapes)

add_executable(stress_cli_test stress_cli_test.cpp)
target_link_libraries(stress_cli_test PRIVATE subdivkit::io vendor::json subdivkit_test_support
                      GTest::gtest_main)
target_compile_definitions(stress_cli_test PRIVATE SUBDIVKIT_EXE="$<TARGET_FILE:subdivkit_cli>")
if(SUBDIVKIT_SANITIZE)
  # Level 11 (16.7 million faces) takes minutes and gigabytes under ASan. Level 9 (25 MB) was
  # too quick on an idle machine: the run finished before the SIGINT sent after 300 ms. Level
  # 10 (100 MB) takes seconds under ASan, so the signal lands mid-run.
  target_compile_definitions(stress_cli_test PRIVATE SUBDIVKIT_INTERRUPT_LEVEL=10)
endif()
add_dependencies(stress_cli_test subdivkit_cli)
subdivkit_target_warnings(stress_cli_test)
gtest_discover_tests(stress_cli_test DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
                     PROPERTIES TIMEOUT 300 ENVIRONMENT "SUBDIVKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

add_executable(bad_input_test bad_input_test.cpp)
target_link_libraries(bad_input_test PRIVATE subdivkit::io subdivkit::scene vendor::json
                      subdivkit_test_support GTest::gtest_main)
target_compile_definitions(bad_input_test PRIVATE SUBDIVKIT_EXE="$<TARGET_FILE:subdivkit_cli>")
add_dependencies(bad_input_test subdivkit_cli)
subdivkit_target_warnings(bad_input_test)
gtest_discover_tests(bad_input_test DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
                     PROPERTIES TIMEOUT 300 ENVIRONMENT "SUBDIVKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
