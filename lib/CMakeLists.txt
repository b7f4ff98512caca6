# One target per module, named subdivkit::<module>; headers and sources side by side, included
# as "subdivkit/<module>/<file>.h" from this folder.

subdivkit_module(core SOURCES subdivkit/core/atomic_file.cpp subdivkit/core/mesh.cpp DEPS vendor::openmesh Threads::Threads)
# Its own unit: a warning pragma that must precede the standard headers (see the file).
set_source_files_properties(subdivkit/core/mesh.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
subdivkit_module(shapes SOURCES subdivkit/shapes/solids.cpp DEPS subdivkit::core)
subdivkit_module(subdiv SOURCES subdivkit/subdiv/split.cpp DEPS subdivkit::core)
subdivkit_module(normals SOURCES subdivkit/normals/face_average.cpp DEPS subdivkit::core subdivkit::subdiv)
subdivkit_module(io SOURCES subdivkit/io/gltf_write.cpp subdivkit/io/gltf_scan.cpp subdivkit/io/gltf_validate.cpp
                 subdivkit/io/gltf_read.cpp subdivkit/io/gltf_material.cpp subdivkit/io/gltf_scene.cpp
                 subdivkit/io/gltf_scene_export.cpp
                 DEPS subdivkit::core subdivkit::memory subdivkit::scene vendor::tinygltf vendor::json vendor::glm vendor::fmt)
subdivkit_module(scene SOURCES subdivkit/scene/scene.cpp subdivkit/scene/objects.cpp DEPS subdivkit::core vendor::glm vendor::json)
subdivkit_module(lighting SOURCES subdivkit/lighting/lighting.cpp DEPS subdivkit::scene vendor::glm)
subdivkit_module(raster SOURCES subdivkit/raster/image.cpp
                 subdivkit/raster/render.cpp subdivkit/raster/clip.cpp subdivkit/raster/setup.cpp
                 subdivkit/raster/fill.cpp subdivkit/raster/wireframe.cpp
                 subdivkit/raster/resolve.cpp subdivkit/raster/shade.cpp DEPS subdivkit::core subdivkit::scene subdivkit::lighting
                 vendor::stb Threads::Threads)

subdivkit_module(metrics SOURCES subdivkit/metrics/sphere_error.cpp subdivkit/metrics/normal_error.cpp
                 subdivkit/metrics/quality.cpp DEPS subdivkit::core)
subdivkit_module(memory SOURCES subdivkit/memory/huge_pages.cpp subdivkit/memory/budget.cpp
                 DEPS subdivkit::core)
# The huge-page operator new (large_pages_new.cpp), compiled once: link it into executables only
# (the CLI, memory_test, the benchmarks), never into a library, since a program has one.
add_library(subdivkit_large_pages_new OBJECT subdivkit/memory/large_pages_new.cpp)
target_link_libraries(subdivkit_large_pages_new PUBLIC subdivkit::memory)
subdivkit_target_warnings(subdivkit_large_pages_new)
add_library(subdivkit::large_pages_new ALIAS subdivkit_large_pages_new)
subdivkit_module(sphere SOURCES subdivkit/sphere/pipeline.cpp subdivkit/sphere/direct.cpp
                 subdivkit/sphere/direct_normals.cpp
                 subdivkit/sphere/error_table.cpp
                 DEPS subdivkit::core subdivkit::shapes subdivkit::subdiv subdivkit::normals
                      subdivkit::memory Threads::Threads)
subdivkit_module(sweep SOURCES subdivkit/sweep/plan.cpp subdivkit/sweep/journal.cpp
                 subdivkit/sweep/run.cpp DEPS subdivkit::core vendor::fmt Threads::Threads)
subdivkit_module(compare SOURCES subdivkit/compare/schemes.cpp subdivkit/compare/sweep.cpp
                 subdivkit/compare/report.cpp subdivkit/compare/sheet.cpp
                 subdivkit/compare/sweep_plan.cpp subdivkit/compare/bench.cpp
                 subdivkit/compare/reference_opensubdiv.cpp
                 subdivkit/compare/reference_cgal.cpp subdivkit/compare/reference_openmesh.cpp
                 DEPS subdivkit::metrics subdivkit::normals subdivkit::subdiv subdivkit::shapes
                      subdivkit::sphere subdivkit::raster subdivkit::io subdivkit::sweep vendor::openmesh_tools vendor::opensubdiv vendor::cgal vendor::fmt vendor::json)
subdivkit_module(view SOURCES subdivkit/view/sphere_view.cpp
                 DEPS subdivkit::core subdivkit::scene subdivkit::lighting subdivkit::metrics subdivkit::shapes subdivkit::subdiv
                      subdivkit::sphere)
subdivkit_module(stress SOURCES subdivkit/stress/checks.cpp subdivkit/stress/stress.cpp
                 subdivkit/stress/report.cpp
                 DEPS subdivkit::subdiv subdivkit::shapes subdivkit::metrics subdivkit::sweep vendor::cgal vendor::fmt
                      vendor::json Threads::Threads)

# Part 2 of the scene format: objects assembled into world-space meshes, the ray engine over
# Embree, the Whitted tracer, radiosity, and the method dispatch the CLI and Python share.
subdivkit_module(assembly SOURCES subdivkit/assembly/assembly.cpp
                 DEPS subdivkit::core subdivkit::scene subdivkit::subdiv subdivkit::shapes
                      subdivkit::normals subdivkit::io vendor::glm)
subdivkit_module(rays SOURCES subdivkit/rays/engine.cpp DEPS subdivkit::core vendor::glm vendor::embree)
subdivkit_module(trace SOURCES subdivkit/trace/whitted.cpp
                 DEPS subdivkit::assembly subdivkit::lighting subdivkit::rays subdivkit::raster
                      Threads::Threads)
subdivkit_module(radiosity SOURCES subdivkit/radiosity/form_factors.cpp subdivkit/radiosity/solve.cpp
                 subdivkit/radiosity/output.cpp
                 DEPS subdivkit::assembly subdivkit::lighting subdivkit::rays subdivkit::raster
                      subdivkit::trace subdivkit::io Threads::Threads)
subdivkit_module(convert SOURCES subdivkit/convert/subdivide_model.cpp
                 DEPS subdivkit::io subdivkit::subdiv subdivkit::normals)
subdivkit_module(render SOURCES subdivkit/render/scene_render.cpp subdivkit/render/scene_export.cpp
                 DEPS subdivkit::assembly subdivkit::raster subdivkit::trace subdivkit::radiosity)
