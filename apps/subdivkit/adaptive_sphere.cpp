#include "adaptive_sphere.h"

#include "subdivkit/core/stopwatch.h"

#include "subdivkit/core/error.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/view/sphere_view.h"

#include <fmt/core.h>

namespace subdivkit::cli {

void add_adaptive_options(CLI::App* cmd, AdaptiveArgs& args) {
    cmd->add_flag("--adaptive", args.enabled,
                  "Refine the sphere (icosahedron base, midpoint, red-green) only where the "
                  "scene's camera needs it");
    cmd->add_option("--max-pixel-error", args.max_pixel_error,
                    "--adaptive: largest screen-space error, pixels")
        ->capture_default_str();
    cmd->add_option("--interior-pixel-error", args.interior_pixel_error,
                    "--adaptive: error allowed off the silhouette, pixels (default: "
                    "--max-pixel-error)");
    cmd->add_option("--adaptive-normal-angle", args.max_normal_angle,
                    "--adaptive: also refine while a face's normals spread by more (degrees)");
    cmd->add_option("--max-adaptive-level", args.max_level, "--adaptive: deepest level")
        ->capture_default_str();
}

core::MeshBuffers adaptive_sphere_buffers(const AdaptiveArgs& args, const scene::Scene& scene,
                                          double radius) {
    if (args.max_level < 0 || args.max_level > 20)
        core::fail<core::InvalidInput>("--max-adaptive-level ", args.max_level,
                                       " is outside 0 ... 20");
    core::Stopwatch clock;
    const core::Sphere sphere{{0, 0, 0}, radius};
    auto a = view::adaptive_sphere(
        scene, {.base = shapes::Base::icosahedron,
                .sphere = sphere,
                .target = {.max_pixel_error = args.max_pixel_error,
                           .interior_pixel_error = args.interior_pixel_error,
                           .max_normal_angle_deg = args.max_normal_angle},
                .max_level = args.max_level});
    const double t_refine = clock.lap();
    auto buffers = core::to_indexed_buffers(
        a.mesh, normals::analytic_normals(a.mesh, subdiv::SphereProjection(sphere)));
    const double t_buffers = clock.lap();
    fmt::print("adaptive: {} faces, {} vertices ({} split as selected, {} forced, {} green), "
               "deepest level {}, for {}x{}\n",
               a.mesh.n_faces(), a.mesh.n_vertices(), a.stats.selected, a.stats.forced,
               a.stats.green, a.stats.deepest, scene.image.width, scene.image.height);
    fmt::print("  error:  worst screen-space {:.3f} px (silhouette {:.3f} px) over {} visible "
               "faces, target {} px\n",
               a.error.worst_pixel_error, a.error.worst_silhouette_pixel_error,
               a.error.visible_faces, args.max_pixel_error);
    fmt::print("  time:   refine {:.3f} ms, buffers {:.3f} ms\n", t_refine, t_buffers);
    return buffers;
}

}  // namespace subdivkit::cli
