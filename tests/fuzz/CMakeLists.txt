# libFuzzer targets (configure with clang and -DSUBDIVKIT_FUZZ=ON; tools/fuzz.sh builds and runs
# them over the corpora in tests/data/bad and data/scenes).
foreach(target gltf_fuzz scene_fuzz)
  add_executable(${target} ${target}.cpp)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(gltf_fuzz PRIVATE subdivkit::io)
target_link_libraries(scene_fuzz PRIVATE subdivkit::scene)
