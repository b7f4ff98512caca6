#pragma once
// `subdivkit sphere --adaptive` and `render --adaptive`: a sphere refined for one camera
// (view::adaptive_sphere), with analytic normals, and the summary both commands print.

#include "subdivkit/core/buffers.h"
#include "subdivkit/scene/scene.h"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace subdivkit::cli {

struct AdaptiveArgs {
    bool enabled = false;                          ///< --adaptive
    double max_pixel_error = 0.5;                  ///< --max-pixel-error
    std::optional<double> interior_pixel_error;    ///< --interior-pixel-error
    std::optional<double> interior_shading_error;  ///< --interior-shading-error
    std::optional<double> max_normal_angle;        ///< --adaptive-normal-angle (Gouraud)
    int max_level = 12;                            ///< --max-adaptive-level
    double grazing_band = 3.0;                     ///< --grazing-band (0: off)
};

/// Registers --adaptive and its options on `cmd`.
void add_adaptive_options(CLI::App* cmd, AdaptiveArgs& args);

/// The unit sphere scaled to `radius`, refined for `scene`'s camera, as indexed buffers with
/// analytic normals; prints faces, time and the achieved worst screen-space error.
core::MeshBuffers adaptive_sphere_buffers(const AdaptiveArgs& args, const scene::Scene& scene,
                                          double radius);

}  // namespace subdivkit::cli
