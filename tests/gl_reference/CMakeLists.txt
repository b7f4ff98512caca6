# The OpenGL reference renderer (Mesa's llvmpipe through OSMesa, headless) and the tests that
# compare the bundled rasterizer against it. Test-only code: nothing in lib/ depends on it.
if(NOT TARGET vendor::osmesa)
  message(FATAL_ERROR "the OpenGL reference tests need Mesa's OSMesa (libosmesa6-dev); "
                      "run tools/setup.sh")
endif()

# Embed the shaders as string literals; configuring again when a shader changes.
set(_shader_dir ${CMAKE_CURRENT_SOURCE_DIR}/shaders)
file(READ ${_shader_dir}/lighting.glsl LIGHTING_GLSL)
file(READ ${_shader_dir}/scene.vert SCENE_VERT)
file(READ ${_shader_dir}/scene.frag SCENE_FRAG)
file(READ ${_shader_dir}/lines.vert LINES_VERT)
file(READ ${_shader_dir}/lines.frag LINES_FRAG)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${_shader_dir}/lighting.glsl ${_shader_dir}/scene.vert ${_shader_dir}/scene.frag
             ${_shader_dir}/lines.vert ${_shader_dir}/lines.frag)
configure_file(shader_sources.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp @ONLY)

add_library(subdivkit_gl_reference STATIC
  reference_renderer.cpp
  image_compare.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp
)
target_include_directories(subdivkit_gl_reference PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(subdivkit_gl_reference PUBLIC subdivkit::core subdivkit::scene vendor::glm
                      PRIVATE vendor::osmesa vendor::stb)
subdivkit_target_warnings(subdivkit_gl_reference)

if(NOT SUBDIVKIT_BUILD_TESTS)
  return()  # built for the benchmarks only
endif()

subdivkit_test(gl_reference_test
  SOURCES reference_renderer_test.cpp image_compare_test.cpp
  DEPS subdivkit_gl_reference)

# Against the bundled rasterizer (once the raster module is registered in lib/).
if(TARGET subdivkit::raster)
  subdivkit_test(raster_vs_gl_test
    SOURCES raster_vs_gl_test.cpp scene_meshes.cpp
    DEPS subdivkit_gl_reference subdivkit::raster subdivkit::normals subdivkit::shapes
         subdivkit::subdiv)
  target_compile_definitions(raster_vs_gl_test PRIVATE
    SUBDIVKIT_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}"
    SUBDIVKIT_GL_FAILURE_DIR="${CMAKE_CURRENT_BINARY_DIR}/failures")
endif()
