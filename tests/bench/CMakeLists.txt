# Google Benchmark suites: one binary per file, Release builds only give meaningful figures.
# subdivkit_bench(<name> SOURCES files... DEPS targets...) builds bench/<name> with the CLI's
# huge-page operator new (subdivkit::large_pages_new), so that ours and the peers allocate
# alike, and bench/<name>_small_pages without it, to measure what huge pages buy.
# Each also gets a ctest entry, bench.<name>, that runs every benchmark once (one iteration, no
# figures; SUBDIVKIT_BENCH_SMOKE tells a suite, see smoke.h): a benchmark that no longer builds
# or runs fails the tests instead of rotting.
find_package(benchmark REQUIRED)

function(subdivkit_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  # The sources are compiled once; the two executables differ only in the operator new linked.
  add_library(${name}_objects OBJECT ${ARG_SOURCES})
  target_link_libraries(${name}_objects PUBLIC ${ARG_DEPS} subdivkit::memory benchmark::benchmark)
  target_include_directories(${name}_objects PUBLIC ${PROJECT_SOURCE_DIR}/tests)
  subdivkit_target_warnings(${name}_objects)
  add_executable(${name})
  target_link_libraries(${name} PRIVATE subdivkit::large_pages_new)
  add_executable(${name}_small_pages)
  foreach(target ${name} ${name}_small_pages)
    target_link_libraries(${target} PRIVATE ${name}_objects)
    subdivkit_target_warnings(${target})
    set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  endforeach()
  add_test(NAME bench.${name} COMMAND ${name} --benchmark_min_time=0 --benchmark_format=console)
  set_tests_properties(bench.${name} PROPERTIES TIMEOUT 300
                       ENVIRONMENT "SUBDIVKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR};SUBDIVKIT_BENCH_SMOKE=1")
endfunction()

subdivkit_bench(split_bench SOURCES split_bench.cpp DEPS subdivkit::subdiv subdivkit::shapes)
subdivkit_bench(io_bench SOURCES io_bench.cpp DEPS subdivkit::io subdivkit::normals subdivkit::subdiv subdivkit::shapes)
subdivkit_bench(raster_bench SOURCES raster_bench.cpp
                DEPS subdivkit::raster subdivkit::normals subdivkit::subdiv subdivkit::shapes)
subdivkit_bench(metrics_bench SOURCES metrics_bench.cpp DEPS subdivkit::metrics subdivkit::subdiv subdivkit::shapes)
# Our rasterizer against Mesa's llvmpipe, same scene, same run, same thread count.
subdivkit_bench(gl_reference_bench SOURCES gl_reference_bench.cpp
                DEPS subdivkit_gl_reference subdivkit::raster subdivkit::normals subdivkit::shapes
                     subdivkit::subdiv subdivkit::sphere subdivkit::assembly)
target_compile_definitions(gl_reference_bench_objects PRIVATE SUBDIVKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Ours against OpenSubdiv, CGAL and OpenMesh: the contestants (peers*.cpp, compiled once; the
# OpenSubdiv and OpenMesh ones run compare/references.h), driven by peers_bench (--table: the
# README's table).
if(TARGET vendor::cgal AND TARGET vendor::opensubdiv)
  add_library(subdivkit_peers STATIC peers.cpp peers_cgal.cpp)
  target_link_libraries(subdivkit_peers PUBLIC subdivkit::compare subdivkit::sphere subdivkit::normals
                        subdivkit::subdiv subdivkit::shapes vendor::cgal vendor::fmt)
  subdivkit_target_warnings(subdivkit_peers)
  subdivkit_bench(peers_bench SOURCES peers_bench.cpp DEPS subdivkit_peers)
endif()
# The Whitted tracer on the example scenes, against the ray engine alone on the same rays.
subdivkit_bench(trace_bench SOURCES trace_bench.cpp DEPS subdivkit::render subdivkit::rays subdivkit::assembly)
target_compile_definitions(trace_bench_objects PRIVATE SUBDIVKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Adaptive against uniform spheres, generate + render, side by side.
subdivkit_bench(adaptive_bench SOURCES adaptive_bench.cpp
                DEPS subdivkit::view subdivkit::sphere subdivkit::raster subdivkit::normals)
# Radiosity: solve time and memory against patches, the form-factor rays against the engine
# alone, schemes compared by the room's radiosity, and the hemicube alternative's cost.
subdivkit_bench(radiosity_bench SOURCES radiosity_bench.cpp DEPS subdivkit::radiosity subdivkit::raster)
