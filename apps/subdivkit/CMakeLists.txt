# The command-line tool: main.cpp plus one file per subcommand (the only code that prints).
add_executable(subdivkit_cli
  main.cpp
  data_dir.cpp
  sphere_command.cpp
  render_command.cpp
  scene_command.cpp
  sheet_command.cpp
  info_command.cpp
  gltf_input.cpp
  subdivide_command.cpp
  stress_command.cpp
  interrupt.cpp
  progress.cpp
  compare_command.cpp
  bench_command.cpp
  compare_support.cpp
  resumable.cpp
  adaptive_sphere.cpp
  radiosity_command.cpp
  radiosity_report.cpp
)
set_target_properties(subdivkit_cli PROPERTIES OUTPUT_NAME subdivkit
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_BINDIR})
target_link_libraries(subdivkit_cli PRIVATE subdivkit::shapes subdivkit::subdiv subdivkit::normals
                      subdivkit::io subdivkit::convert vendor::cli11 vendor::fmt vendor::stb vendor::json)
subdivkit_target_warnings(subdivkit_cli)
target_link_libraries(subdivkit_cli PRIVATE subdivkit::sphere subdivkit::memory
                      subdivkit::large_pages_new)  # huge-page operator new
target_link_libraries(subdivkit_cli PRIVATE subdivkit::stress)
target_link_libraries(subdivkit_cli PRIVATE subdivkit::compare subdivkit::raster subdivkit::sweep
                      subdivkit::render subdivkit::view subdivkit::radiosity)
install(TARGETS subdivkit_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
