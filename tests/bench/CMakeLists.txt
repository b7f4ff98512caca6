# Google Benchmark suites: one binary per file, Release builds only give meaningful figures.
# subdivkit_bench(<name> SOURCES files... DEPS targets...) builds bench/<name> with the CLI's
# huge-page operator new (lib/subdivkit/memory/large_pages_new.cpp), so that ours and the peers
# allocate alike, and bench/<name>_small_pages without it, to measure what huge pages buy.
find_package(benchmark REQUIRED)

function(subdivkit_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  foreach(variant IN ITEMS "" "_small_pages")
    set(target ${name}${variant})
    if(variant STREQUAL "")
      add_executable(${target} ${ARG_SOURCES} ${PROJECT_SOURCE_DIR}/lib/subdivkit/memory/large_pages_new.cpp)
    else()
      add_executable(${target} ${ARG_SOURCES})
    endif()
    target_link_libraries(${target} PRIVATE ${ARG_DEPS} subdivkit::memory benchmark::benchmark)
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    subdivkit_target_warnings(${target})
    set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  endforeach()
endfunction()

subdivkit_bench(split_bench SOURCES split_bench.cpp DEPS subdivkit::subdiv subdivkit::shapes)
