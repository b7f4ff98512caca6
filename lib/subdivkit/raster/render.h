#pragma once
// The bundled software rasterizer: a triangle mesh and a scene in, an 8-bit RGB image out.
//
// Pipeline (docs/SCENE_FORMAT.md fixes what each stage must produce; one file a stage):
//   vertex     render.cpp: object → world (model_matrix) → clip (projection · view); normals
//              by the inverse transpose; Gouraud colours lit here
//   clip       clip.cpp: facing from the homogeneous determinant, outcodes, Sutherland–Hodgman
//              against the near and far planes (and a guard band in x, y)
//   setup      setup.cpp: culling, trivial rejection, clipping, perspective divide, viewport,
//              snapping to 1/256 pixel, binning into tiles
//   fill       fill.cpp: per tile and thread: fixed-point edge functions sampled at pixel
//              centres with a top-left rule, depth test LESS, perspective-correct (or linear)
//              interpolation, shading; each tile sees its triangles in mesh order, so the image
//              does not depend on the thread count
//   wireframe  wireframe.cpp: optional overlay, through the same near/far clip and viewport
//   resolve    resolve.cpp: the SSAA box filter to 8 bits. render() without the wireframe
//              overlay runs it tile by tile inside the fill, on each tile's scratch samples, so
//              it needs no framebuffer and no pass over the whole image.

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/progress.h"
#include "subdivkit/raster/image.h"
#include "subdivkit/scene/scene.h"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace subdivkit::raster {

/// Time per stage (milliseconds, wall clock) and what each stage saw. render() without the
/// wireframe clears and resolves inside the fill: raster_ms includes both, resolve_ms is 0.
struct RenderStats {
    double vertex_ms = 0, setup_ms = 0, raster_ms = 0, overlay_ms = 0, resolve_ms = 0;
    std::size_t triangles = 0;  // in the mesh
    std::size_t culled = 0;     // removed by facing
    std::size_t rejected =
        0;                    // wholly outside the view volume, of zero area, or covering no sample
    std::size_t clipped = 0;  // crossing the near/far plane or the guard band
    std::size_t rasterized = 0;  // screen triangles after clipping
    std::size_t points = 0;  // of their samples, those of small triangles interpolated in set-up
    std::uint64_t fragments = 0;   // samples that passed the depth test and were shaded
    std::size_t lit_vertices = 0;  // Gouraud: vertices lit (only those of drawn triangles)
    double total_ms() const { return vertex_ms + setup_ms + raster_ms + overlay_ms + resolve_ms; }
};

struct RenderOptions {
    int threads = 0;     // 0: std::thread::hardware_concurrency()
    int tile_size = 64;  // samples per tile side
    /// false: evaluate every light and every term of the equation (same image, slower).
    bool skip_inactive_terms = true;
    RenderStats* stats = nullptr;  // filled when set
    /// Colours given per vertex (rgb triples, as long as mesh.positions): drawn as Gouraud
    /// colours, clamped to [0, 1], with no light model (shading, lights and materials are
    /// ignored); for baked lighting such as radiosity. Empty: the scene's light model.
    std::span<const float> vertex_colors = {};
    /// Optional: "triangles set up" (0, then all once the vertex and setup stages are done),
    /// then "tiles filled", per tile.
    core::ProgressFn progress{};
};

/// Draws `mesh` into `fb` as `scene` says (shading, lights, culling, the wireframe overlay),
/// without clearing it first; `fb` is the sample grid (scene.ssaa is not applied here). The
/// camera's aspect (when null) comes from scene.image, not from `fb`.
/// \throw core::InvalidInput for an index out of range, buffers of inconsistent length or an
///        invalid scene (scene::validate).
void draw(const core::MeshBuffers& mesh, const scene::Scene& scene, Framebuffer& fb,
          const RenderOptions& opts = {});

/// One of several draws into one image: a mesh and the scene it is drawn with (its own materials,
/// model matrix, shading, …).
struct DrawCall {
    const core::MeshBuffers* mesh = nullptr;
    scene::Scene scene;
};

/// Several draws, in order, into one image of draws[0].scene's size, ssaa and background: the
/// same image, bit for bit, as one framebuffer cleared once, draw() of each, then resolve();
/// without a wireframe overlay each tile is cleared, filled by every draw in turn and resolved on
/// its own. stats: summed over the draws. \throw core::InvalidInput for no draws, a null mesh,
/// or what draw() rejects.
Image render(const std::vector<DrawCall>& draws, const RenderOptions& opts = {});

/// The whole render: (width·ssaa) × (height·ssaa) samples cleared to the background, draw(),
/// then resolve() to width × height pixels (the same image, bit for bit, however it is done:
/// without the wireframe overlay each tile is cleared, drawn and resolved on its own).
Image render(const core::MeshBuffers& mesh, const scene::Scene& scene,
             const RenderOptions& opts = {});

}  // namespace subdivkit::raster
