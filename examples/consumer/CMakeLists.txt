# A project that uses an installed subdivkit, as any outside consumer would:
#   cmake -S examples/consumer -B consumer-build -DCMAKE_PREFIX_PATH=<subdivkit prefix>
#   cmake --build consumer-build && consumer-build/icosphere out.glb
cmake_minimum_required(VERSION 3.25)
project(subdivkit_consumer LANGUAGES CXX)

find_package(subdivkit 0.1 REQUIRED)

add_executable(icosphere main.cpp)
target_link_libraries(icosphere PRIVATE subdivkit::shapes subdivkit::subdiv subdivkit::normals
                      subdivkit::io)
