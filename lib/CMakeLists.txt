# One target per module, named subdivkit::<module>; headers and sources side by side, included
# as "subdivkit/<module>/<file>.h" from this folder.

subdivkit_module(core SOURCES subdivkit/core/atomic_file.cpp DEPS vendor::openmesh)
subdivkit_module(shapes SOURCES subdivkit/shapes/solids.cpp DEPS subdivkit::core)
subdivkit_module(subdiv SOURCES subdivkit/subdiv/split.cpp DEPS subdivkit::core)
subdivkit_module(normals SOURCES subdivkit/normals/face_average.cpp DEPS subdivkit::core subdivkit::subdiv)
subdivkit_module(io SOURCES subdivkit/io/gltf_write.cpp subdivkit/io/gltf_validate.cpp
                 subdivkit/io/gltf_read.cpp subdivkit/io/gltf_material.cpp subdivkit/io/gltf_scene.cpp
                 DEPS subdivkit::core subdivkit::scene vendor::tinygltf vendor::json vendor::glm)
subdivkit_module(scene SOURCES subdivkit/scene/scene.cpp DEPS subdivkit::core vendor::glm vendor::json)
subdivkit_module(raster SOURCES subdivkit/raster/image.cpp subdivkit/raster/lighting.cpp
                 subdivkit/raster/render.cpp subdivkit/raster/clip.cpp subdivkit/raster/setup.cpp
                 subdivkit/raster/fill.cpp subdivkit/raster/wireframe.cpp
                 subdivkit/raster/resolve.cpp DEPS subdivkit::core subdivkit::scene vendor::stb Threads::Threads)

subdivkit_module(metrics SOURCES subdivkit/metrics/sphere_error.cpp subdivkit/metrics/normal_error.cpp
                 subdivkit/metrics/quality.cpp DEPS subdivkit::core)
subdivkit_module(memory SOURCES subdivkit/memory/huge_pages.cpp)
subdivkit_module(compare SOURCES subdivkit/compare/schemes.cpp subdivkit/compare/sweep.cpp
                 subdivkit/compare/report.cpp subdivkit/compare/sheet.cpp
                 subdivkit/compare/reference_opensubdiv.cpp
                 subdivkit/compare/reference_cgal.cpp subdivkit/compare/reference_openmesh.cpp
                 DEPS subdivkit::metrics subdivkit::normals subdivkit::subdiv subdivkit::shapes
                      subdivkit::raster vendor::openmesh_tools vendor::opensubdiv vendor::cgal vendor::fmt vendor::json)
subdivkit_module(flat SOURCES subdivkit/flat/flat_sphere.cpp subdivkit/flat/error_target.cpp
                 DEPS subdivkit::core subdivkit::shapes subdivkit::subdiv Threads::Threads)
subdivkit_module(view SOURCES subdivkit/view/sphere_view.cpp
                 DEPS subdivkit::core subdivkit::scene subdivkit::metrics subdivkit::shapes subdivkit::subdiv)
subdivkit_module(stress SOURCES subdivkit/stress/checks.cpp subdivkit/stress/stress.cpp
                 subdivkit/stress/report.cpp
                 DEPS subdivkit::subdiv subdivkit::shapes subdivkit::metrics vendor::cgal vendor::fmt
                      vendor::json Threads::Threads)
