#pragma once
// The reference renderer's GLSL, embedded at configure time from tests/gl_reference/shaders/
// (shader_sources.cpp is generated from shader_sources.cpp.in), so the binaries need no paths.

#include <string_view>

namespace subdivkit::gl_reference {

extern const std::string_view lighting_glsl;  // shaders/lighting.glsl: SCENE_FORMAT.md's equation
extern const std::string_view scene_vert;     // shaders/scene.vert
extern const std::string_view scene_frag;     // shaders/scene.frag
extern const std::string_view lines_vert;     // shaders/lines.vert: the wireframe overlay
extern const std::string_view lines_frag;     // shaders/lines.frag

}  // namespace subdivkit::gl_reference
