find_package(GTest REQUIRED)
include(GoogleTest)

# Folder for the glTF files the tests write and the Khronos glTF-Validator checks (the
# gltf_out fixture, tests/io/CMakeLists.txt), and node, which runs the validator and three.js.
set(SUBDIVKIT_GLTF_OUT ${PROJECT_BINARY_DIR}/tests/gltf_out CACHE INTERNAL
    "Folder for the glTF files the tests write and the validator checks")
find_program(SUBDIVKIT_NODE node)

# subdivkit_test(<name> SOURCES files... DEPS targets... [DEFINITIONS defs...] [GLTF_OUT]):
# one GoogleTest binary, its tests registered with ctest one by one. Tests run in the build
# tree's tests/work folder. GLTF_OUT: it writes files for the validator under
# ${SUBDIVKIT_GLTF_OUT} (compiled in as SUBDIVKIT_GLTF_OUT), so its tests are writers of the
# gltf_out fixture and run after gltf_out_clean, before gltf_validate.
function(subdivkit_test name)
  cmake_parse_arguments(ARG "GLTF_OUT" "" "SOURCES;DEPS;DEFINITIONS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} subdivkit_test_support GTest::gtest_main)
  subdivkit_target_warnings(${name})
  set(properties TIMEOUT 300 ENVIRONMENT "SUBDIVKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(ARG_GLTF_OUT)
    list(APPEND ARG_DEFINITIONS SUBDIVKIT_GLTF_OUT="${SUBDIVKIT_GLTF_OUT}")
    list(APPEND properties FIXTURES_SETUP gltf_out FIXTURES_REQUIRED gltf_out_clean)
  endif()
  if(ARG_DEFINITIONS)
    target_compile_definitions(${name} PRIVATE ${ARG_DEFINITIONS})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES ${properties})
endfunction()

# subdivkit_cli_test(<name> SOURCES... DEPS... [DEFINITIONS...] [GLTF_OUT] [NODE]): an
# end-to-end test of the subdivkit executable, which it runs as a child process: a
# subdivkit_test() built after the CLI, with the CLI's path compiled in as SUBDIVKIT_EXE.
# NODE: node's path too, as SUBDIVKIT_NODE_EXE (for the validator and three.js).
function(subdivkit_cli_test name)
  cmake_parse_arguments(ARG "GLTF_OUT;NODE" "" "SOURCES;DEPS;DEFINITIONS" ${ARGN})
  list(APPEND ARG_DEFINITIONS SUBDIVKIT_EXE="$<TARGET_FILE:subdivkit_cli>")
  if(ARG_NODE)
    list(APPEND ARG_DEFINITIONS
         SUBDIVKIT_NODE_EXE="$<IF:$<BOOL:${SUBDIVKIT_NODE}>,${SUBDIVKIT_NODE},node>")
  endif()
  set(gltf_out)
  if(ARG_GLTF_OUT)
    set(gltf_out GLTF_OUT)
  endif()
  subdivkit_test(${name} SOURCES ${ARG_SOURCES} DEPS ${ARG_DEPS} DEFINITIONS ${ARG_DEFINITIONS}
                 ${gltf_out})
  add_dependencies(${name} subdivkit_cli)
endfunction()

add_library(subdivkit_test_support INTERFACE)
target_include_directories(subdivkit_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(subdivkit_test_support INTERFACE GTest::gtest)

subdivkit_test(core_test SOURCES core/topology_test.cpp core/buffers_test.cpp core/atomic_file_test.cpp
               core/parallel_test.cpp core/progress_test.cpp
               DEPS subdivkit::core subdivkit::shapes)
subdivkit_test(shapes_test SOURCES shapes/solids_test.cpp DEPS subdivkit::shapes)
subdivkit_test(subdiv_test SOURCES subdiv/split_test.cpp subdiv/subdivide_test.cpp subdiv/corners_test.cpp
               DEPS subdivkit::subdiv subdivkit::shapes)
subdivkit_test(normals_test SOURCES normals/face_average_test.cpp
               DEPS subdivkit::normals subdivkit::shapes)
add_subdirectory(io)   # glTF io tests and the Khronos glTF-Validator over their output
add_subdirectory(cli)  # end-to-end tests of the subdivkit executable (after io: shares its folder)
add_subdirectory(gl_reference)  # OpenGL (Mesa llvmpipe) reference renderer and comparisons
add_subdirectory(stress)  # numerical stress, interruption, bad-input corpus
if(SUBDIVKIT_FUZZ)
  add_subdirectory(fuzz)  # libFuzzer targets (clang), run by tools/fuzz.sh
endif()
subdivkit_test(metrics_test SOURCES metrics/sphere_error_test.cpp metrics/normal_error_test.cpp
               metrics/quality_test.cpp DEPS subdivkit::metrics subdivkit::subdiv subdivkit::shapes)
subdivkit_test(sqrt3_test SOURCES subdiv/sqrt3_test.cpp DEPS subdivkit::subdiv subdivkit::shapes)
subdivkit_test(adaptive_test SOURCES subdiv/adaptive_test.cpp DEPS subdivkit::subdiv subdivkit::shapes)
subdivkit_test(metrics_cgal_test SOURCES metrics/hausdorff_cgal_test.cpp
               DEPS subdivkit::metrics subdivkit::subdiv subdivkit::shapes vendor::cgal)
subdivkit_test(sweep_test SOURCES sweep/journal_test.cpp DEPS subdivkit::sweep)
subdivkit_test(compare_test SOURCES compare/schemes_test.cpp compare/report_test.cpp
               DEPS subdivkit::compare vendor::json)
subdivkit_cli_test(compare_cli_test SOURCES compare/compare_cli_test.cpp
                   DEPS subdivkit::raster vendor::json)
subdivkit_test(scene_test SOURCES scene/scene_test.cpp scene/objects_test.cpp
               DEPS subdivkit::scene subdivkit::io)
subdivkit_test(raster_test SOURCES raster/render_test.cpp raster/golden_test.cpp raster/simd_test.cpp
               raster/small_triangle_test.cpp
               DEPS subdivkit::raster subdivkit::normals subdivkit::shapes subdivkit::subdiv)
subdivkit_test(sphere_test SOURCES sphere/direct_test.cpp sphere/direct_normals_test.cpp sphere/error_table_test.cpp sphere/error_table_rows_test.cpp
               sphere/pipeline_test.cpp sphere/projection_accuracy_test.cpp
               DEPS subdivkit::sphere subdivkit::normals subdivkit::shapes subdivkit::subdiv)
subdivkit_test(trace_test SOURCES trace/engine_test.cpp trace/assembly_test.cpp trace/whitted_test.cpp
               DEPS subdivkit::render subdivkit::rays subdivkit::assembly)
subdivkit_test(povray_test SOURCES trace/povray_test.cpp DEPS subdivkit::render subdivkit::assembly)
subdivkit_cli_test(render_cli_test SOURCES trace/render_cli_test.cpp DEPS subdivkit::raster)
subdivkit_test(memory_test SOURCES memory/large_pages_test.cpp
               DEPS subdivkit::memory subdivkit::large_pages_new)

subdivkit_test(view_test SOURCES view/sphere_view_test.cpp
               DEPS subdivkit::view subdivkit::raster subdivkit::normals subdivkit::sphere)
subdivkit_test(radiosity_test SOURCES radiosity/radiosity_test.cpp
               DEPS subdivkit::radiosity subdivkit::render subdivkit::assembly)
# Writes into the validator's folder; reads its output back with three.js too.
subdivkit_cli_test(radiosity_cli_test SOURCES radiosity/radiosity_cli_test.cpp
                   DEPS subdivkit::io subdivkit::raster vendor::json GLTF_OUT NODE)
