#pragma once
// The OpenGL reference renderer: the same meshes and scene files as raster::render, drawn by
// Mesa's llvmpipe through OSMesa (headless, no display), with GLSL shaders that implement
// SCENE_FORMAT.md. It lives in tests/ because it is an instrument for checking the bundled
// rasterizer, not part of the toolkit.

#include "subdivkit/core/buffers.h"
#include "subdivkit/scene/scene.h"

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

namespace subdivkit::gl_reference {

/// OpenGL could not be set up or reported an error; the message says which call and why.
struct GlError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// An 8-bit RGB image (row 0 = top, as in PNG) and which pixels a triangle covers.
struct RenderedImage {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgb;      // 3 bytes per pixel, row-major
    std::vector<std::uint8_t> covered;  // 1 where a triangle was drawn, 0 for background

    std::uint8_t at(int x, int y, int channel) const {
        return rgb[3 * (static_cast<std::size_t>(y) * width + x) + channel];
    }
    bool is_covered(int x, int y) const {
        return covered[static_cast<std::size_t>(y) * width + x] != 0;
    }
};

/// Where a reference render's time went (milliseconds, wall clock).
struct ReferenceTimings {
    double prepare_ms = 0;   // CPU: checks, unwelding for flat shading, vertex upload, uniforms
    double draw_ms = 0;      // clear + draw, up to glFinish: llvmpipe's own work
    double readback_ms = 0;  // glReadPixels of the float colour, row flip, rounding to 8 bits
    double total_ms() const { return prepare_ms + draw_ms + readback_ms; }
};

/// Deliberate small mistakes in the reference's own computation, for the negative controls of
/// the comparison: the scene stays as it is and the renderer gets it slightly wrong, as a bug
/// in a renderer would. Every default leaves the image bit-identical to an unperturbed render
/// (each default is an exact ×1 or +0 in the shader, or switches the step off).
struct Perturbation {
    double color_scale = 1.0;             // every lit colour ×, before the clamp (both sides)
    double back_color_scale = 1.0;        // back faces lit with the back material (two-sided) ×
    double shininess_offset = 0.0;        // added to the specular exponent of both materials
    double spot_exponent_offset = 0.0;    // added to every spot exponent
    double spot_cutoff_offset_deg = 0.0;  // added to every cone half-angle, in degrees
    double distance_scale = 1.0;          // the light distance d in 1/(a + b·d + c·d²) ×
    double directional_tilt_deg = 0.0;    // directional lights turned by this about an axis ⊥
    double light_position_scale = 1.0;    // positional lights' position (world) × about the origin
    glm::dvec3 eye_offset{0.0};           // added to the eye the lighting sees (not the camera)
    double near_clip_scale = 1.0;    // ≥ 1: triangles clipped at near × this (depth as before)
    double pixel_shift_x = 0.0;      // the whole image moved right by this many pixels
    double line_shift_x = 0.0;       // the wireframe only, moved right by this many pixels
    bool show_hidden_lines = false;  // the wireframe without its depth test
};

/// Draws MeshBuffers under a scene::Scene with OpenGL 3.3 core on Mesa's llvmpipe.
///
/// One OSMesa context per object; shader programs are compiled once per (shading,
/// interpolation, light count) and kept. Colour is rendered to an RGBA32F framebuffer (alpha = coverage)
/// and converted on the CPU as round(255 · clamp(c, 0, 1)); background pixels get the scene's
/// background through the same formula. Depth is a 32-bit float buffer, test LESS.
/// Not thread-safe: one renderer per thread.
class ReferenceRenderer {
public:
    /// Creates the OSMesa core-profile context. Sets GALLIUM_DRIVER=llvmpipe unless the
    /// environment already chooses a driver; LP_NUM_THREADS is read by Mesa when the first
    /// context of the process is created (set it before that to fix llvmpipe's thread count).
    /// \throw GlError when OSMesa cannot create or bind a 3.3 core context.
    ReferenceRenderer();
    ~ReferenceRenderer();
    ReferenceRenderer(const ReferenceRenderer&) = delete;
    ReferenceRenderer& operator=(const ReferenceRenderer&) = delete;

    /// Renders `mesh` (object space; `normals` used by gouraud/phong/blinn-phong, face normals
    /// when absent) as SCENE_FORMAT.md defines. Vertex data is uploaded on every call.
    /// The toolkit's `ssaa` key is honoured: ssaa × ssaa samples per pixel, each clamped, their
    /// mean rounded; a pixel counts as covered when any of its samples is. `fill` = false
    /// draws no triangles.
    /// The `wireframe` overlay is drawn as GL_LINES over the surface (see draw_wireframe in the
    /// .cpp); OpenGL's line rasterization is its own (diamond exit), not the toolkit's.
    /// \throw core::InvalidInput for indices out of range or a normals array of the wrong
    ///        length; GlError when OpenGL reports an error.
    RenderedImage render(const core::MeshBuffers& mesh, const scene::Scene& scene,
                         ReferenceTimings* timings = nullptr);

    /// The same render with the deliberate mistakes of `perturbation`.
    /// \throw core::InvalidInput for a near_clip_scale below 1 or non-finite fields, as above.
    RenderedImage render(const core::MeshBuffers& mesh, const scene::Scene& scene,
                         const Perturbation& perturbation, ReferenceTimings* timings = nullptr);

    /// GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile)".
    std::string renderer_description() const;

private:
    struct Context;
    std::unique_ptr<Context> context_;
};

}  // namespace subdivkit::gl_reference
