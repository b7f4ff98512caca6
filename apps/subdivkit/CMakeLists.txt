# The command-line tool: main.cpp plus one file per subcommand (the only code that prints).
add_executable(subdivkit_cli
  main.cpp
  memory_budget.cpp
  sphere_command.cpp
  render_command.cpp
  sheet_command.cpp
  info_command.cpp
  stress_command.cpp
  interrupt.cpp
  compare_command.cpp
  bench_command.cpp
  compare_support.cpp
  sphere_target.cpp
  ${PROJECT_SOURCE_DIR}/lib/subdivkit/memory/large_pages_new.cpp  # huge-page operator new
)
set_target_properties(subdivkit_cli PROPERTIES OUTPUT_NAME subdivkit
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(subdivkit_cli PRIVATE subdivkit::shapes subdivkit::subdiv subdivkit::normals
                      subdivkit::io vendor::cli11 vendor::fmt)
target_compile_definitions(subdivkit_cli PRIVATE SUBDIVKIT_VERSION="${PROJECT_VERSION}")
subdivkit_target_warnings(subdivkit_cli)
target_link_libraries(subdivkit_cli PRIVATE subdivkit::flat subdivkit::memory)
target_link_libraries(subdivkit_cli PRIVATE subdivkit::stress)
target_link_libraries(subdivkit_cli PRIVATE subdivkit::compare subdivkit::raster)
set_source_files_properties(compare_support.cpp PROPERTIES
                            COMPILE_DEFINITIONS SUBDIVKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
