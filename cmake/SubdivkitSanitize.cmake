# Sanitizer and fuzzing builds (see tools/run-tests.sh, which runs both).
#
# SUBDIVKIT_SANITIZE=ON: everything built in this tree (our libraries, the CLI, the tests) with
#   AddressSanitizer and UndefinedBehaviorSanitizer at -Og, every UB report fatal. Vendor
#   libraries come from Debian and stay uninstrumented.
# SUBDIVKIT_FUZZ=ON: the libFuzzer targets in tests/fuzz (clang only): our code is compiled with
#   -fsanitize=fuzzer-no-link,address,undefined, the targets link -fsanitize=fuzzer.
option(SUBDIVKIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SUBDIVKIT_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

if(SUBDIVKIT_SANITIZE AND SUBDIVKIT_FUZZ)
  message(FATAL_ERROR "SUBDIVKIT_SANITIZE and SUBDIVKIT_FUZZ are separate builds; pick one")
endif()

if(SUBDIVKIT_SANITIZE)
  set(_subdivkit_san -fsanitize=address,undefined -fno-sanitize-recover=all
                     -fno-omit-frame-pointer)
  # Later flags win: -Og -g1 replace the build type's optimisation level. -Og, not -O1: with
  # UBSan, GCC 12 compiles -O1 two to three times slower (io_test: 90 CPU-s at -O1 -g, 63 at
  # -O1 -g1, 30 at -Og -g1, 26 at -O1 -g1 with ASan alone), and this tree is most of the test
  # command's time. -g1 keeps file:line in every sanitizer report. GCC's flow analysis reports
  # false maybe-uninitialized warnings in instrumented code (inside OpenMesh's property
  # vectors, for one), so that warning alone is off in this build.
  add_compile_options(${_subdivkit_san} -Og -g1)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(${_subdivkit_san})
endif()

if(SUBDIVKIT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SUBDIVKIT_FUZZ needs clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
  endif()
  # -gline-tables-only (clang's -g1): file:line in every report without full debug
  # information, as -g1 in the sanitizer tree.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -O1 -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()
