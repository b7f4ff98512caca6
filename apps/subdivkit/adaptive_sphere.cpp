#include "adaptive_sphere.h"

#include "subdivkit/core/stopwatch.h"

#include "subdivkit/core/error.h"
#include "subdivkit/view/sphere_view.h"

#include <fmt/core.h>

#include <cmath>

namespace subdivkit::cli {

void add_adaptive_options(CLI::App* cmd, AdaptiveArgs& args) {
    cmd->add_flag("--adaptive", args.enabled,
                  "Refine the sphere (midpoint, red-green, from the base --pixels would pick) "
                  "only where the scene's camera needs it");
    cmd->add_option("--max-pixel-error", args.max_pixel_error,
                    "--adaptive: largest screen-space error, pixels")
        ->capture_default_str();
    cmd->add_option("--interior-pixel-error", args.interior_pixel_error,
                    "--adaptive: error allowed off the silhouette, pixels (default: "
                    "--max-pixel-error)");
    cmd->add_option("--interior-shading-error", args.interior_shading_error,
                    "--adaptive: a face off the silhouette is also done when the shading it "
                    "shows may be off by at most this many 8-bit levels (Phong / Blinn-Phong)");
    cmd->add_option("--adaptive-normal-angle", args.max_normal_angle,
                    "--adaptive: also refine while a face's normals spread by more (degrees)");
    cmd->add_option("--max-adaptive-level", args.max_level, "--adaptive: deepest level")
        ->capture_default_str();
    cmd->add_option("--grazing-band", args.grazing_band,
                    "--adaptive: within this many pixels of the outline, at least the uniform "
                    "level --pixels would pick, so the image there is the uniform sphere's "
                    "(0: off; the icosahedron refined face by face)")
        ->capture_default_str();
}

core::MeshBuffers adaptive_sphere_buffers(const AdaptiveArgs& args, const scene::Scene& scene,
                                          double radius) {
    if (args.max_level < 0 || args.max_level > 20)
        core::fail<core::InvalidInput>("--max-adaptive-level ", args.max_level,
                                       " is outside 0 ... 20");
    if (!(args.grazing_band >= 0.0) || !std::isfinite(args.grazing_band))
        core::fail<core::InvalidInput>("--grazing-band ", args.grazing_band,
                                       " is not a number of pixels >= 0");
    core::Stopwatch clock;
    const core::Sphere sphere{{0, 0, 0}, radius};
    const view::AdaptiveSphereOptions opts{
        .base = shapes::Base::icosahedron,
        .sphere = sphere,
        .target = {.max_pixel_error = args.max_pixel_error,
                   .interior_pixel_error = args.interior_pixel_error,
                   .interior_shading_error = args.interior_shading_error,
                   .max_normal_angle_deg = args.max_normal_angle},
        .max_level = args.max_level,
        .match_uniform = args.grazing_band > 0.0,
        .grazing_band_px = args.grazing_band > 0.0 ? args.grazing_band : 3.0};
    const auto reference = opts.match_uniform
                               ? view::uniform_reference(scene, sphere, args.max_pixel_error,
                                                         args.max_level)
                               : std::nullopt;
    auto a = view::adaptive_sphere_buffers(scene, opts);
    const double t_refine = clock.lap();
    const auto error = view::view_error(view::triangles_of(a.buffers),
                                        view::SphereView(scene, sphere, opts.target));
    const double t_error = clock.lap();
    fmt::print(
        "adaptive: {} faces, {} vertices ({} split as selected, {} forced, {} green), "
        "deepest level {}, for {}x{}\n",
        a.buffers.triangle_count(), a.buffers.vertex_count(), a.stats.selected, a.stats.forced,
        a.stats.green, a.stats.deepest, scene.image.width, scene.image.height);
    if (reference)
        fmt::print(
            "  base:   {}, level {} within {} px of the outline (the uniform --pixels "
            "level)\n",
            shapes::to_string(reference->base), reference->level, args.grazing_band);
    else fmt::print("  base:   icosahedron (no grazing band)\n");
    fmt::print(
        "  error:  worst screen-space {:.3f} px (silhouette {:.3f} px) over {} visible "
        "faces, target {} px\n",
        error.worst_pixel_error, error.worst_silhouette_pixel_error, error.visible_faces,
        args.max_pixel_error);
    if (args.interior_shading_error)
        fmt::print("  shading: worst bound off the silhouette {:.3f}/255, target {}/255\n",
                   error.worst_shading_error, *args.interior_shading_error);
    fmt::print("  time:   refine to buffers {:.3f} ms (measuring the error {:.3f} ms)\n", t_refine,
               t_error);
    return std::move(a.buffers);
}

}  // namespace subdivkit::cli
