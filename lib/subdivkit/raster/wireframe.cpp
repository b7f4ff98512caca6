// The wireframe overlay: every edge of the faces that survived culling, clipped against the
// near and far planes (clip.cpp), through the same viewport transform as the triangles
// (setup), stepped one sample at a time and depth-tested against the filled surface.

#include "subdivkit/raster/pipeline.h"

#include <algorithm>
#include <cmath>

namespace subdivkit::raster::detail {

namespace {

/// Eye-space distance along the view axis of a window depth, for the wireframe's depth test.
double eye_depth(double z_window, double near, double far) {
    const double z_ndc = 2.0 * z_window - 1.0;
    return 2.0 * far * near / ((far + near) - z_ndc * (far - near));
}

}  // namespace

void draw_wireframe(const core::MeshBuffers& mesh, std::span<const dvec4> p_clip,
                    const std::vector<std::uint32_t>& faces, const scene::Scene& scene,
                    Framebuffer& fb) {
    const int width = fb.width(), height = fb.height();
    const glm::vec3 line_color(scene.wireframe_color);
    const int thickness =
        std::max(1, static_cast<int>(std::lround(static_cast<double>(width) / scene.image.width)));
    const double near = scene.camera.near, far = scene.camera.far;
    auto plot = [&](double xs, double ys, double z) {
        const int cx = static_cast<int>(std::floor(xs)) - (thickness - 1) / 2;
        const int cy = static_cast<int>(std::floor(ys)) - (thickness - 1) / 2;
        const double line_depth = eye_depth(z, near, far);
        for (int j = 0; j < thickness; ++j)
            for (int i = 0; i < thickness; ++i) {
                const int x = cx + i, y = cy + j;
                if (x < 0 || y < 0 || x >= width || y >= height) continue;
                // 1% of the eye depth: edges on the visible surface pass, hidden ones do not.
                if (line_depth <= eye_depth(fb.depth(x, y), near, far) * 1.01)
                    fb.color(x, y) = line_color;
            }
    };
    for (const std::uint32_t f : faces)
        for (int k = 0; k < 3; ++k) {
            dvec4 a = p_clip[mesh.indices[3 * f + k]],
                  b = p_clip[mesh.indices[3 * f + (k + 1) % 3]];
            if (!clip_segment_near_far(a, b)) continue;
            const dvec3 sa = ndc_to_screen(dvec3(a) / a.w, width, height);
            const dvec3 sb = ndc_to_screen(dvec3(b) / b.w, width, height);
            const double span = std::max(std::abs(sb.x - sa.x), std::abs(sb.y - sa.y));
            if (!(span < 1e7)) continue;  // off-screen far beyond any image
            const int steps = std::max(1, static_cast<int>(std::ceil(span)));
            for (int s = 0; s <= steps; ++s) {
                const double u = static_cast<double>(s) / steps;
                const dvec3 q = sa + u * (sb - sa);
                plot(q.x, q.y, q.z);
            }
        }
}

}  // namespace subdivkit::raster::detail
