#pragma once
// The parts of `subdivkit sphere` that skip work: error-targeted generation (--max-error,
// --max-normal-angle, --pixels choose base, scheme and level before anything is generated) and
// the flat path (midpoint spheres with analytic or no normals go straight into glTF buffers,
// with no OpenMesh connectivity).

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace subdivkit::cli {

struct SphereTargetArgs {
    std::optional<double> max_error;         ///< radial deviation, model units
    std::optional<double> max_normal_angle;  ///< facet angle, degrees
    std::optional<double> pixels;            ///< sphere diameter on screen
    int threads = 1;                         ///< flat path only; output is the same
    bool generic = false;                    ///< force the OpenMesh path
};

/// Registers --max-error, --max-normal-angle, --pixels, --threads and --generic on `cmd`.
void add_sphere_target_options(CLI::App* cmd, SphereTargetArgs& args);

/// With a target set, replaces `scheme`, `base` and `level` by the cheapest choice that meets it
/// (keeping --scheme or --base when the user gave them), and prints what it chose and the error
/// it achieves. Does nothing without a target. \throw core::InvalidInput for an impossible or
/// bad target, or a target combined with --level.
void apply_sphere_target(const CLI::App* cmd, const SphereTargetArgs& args, double radius,
                         std::string& scheme, std::string& base, int& level);

/// True when the flat path can produce this request: midpoint scheme, analytic or no normals.
bool flat_path_applies(const SphereTargetArgs& args, const std::string& scheme,
                       const std::string& normals);

/// The flat path: checks the memory budget and the uint32 limit, builds the buffers, writes the
/// glTF file (written to a temporary name and renamed by io::write_gltf) and prints the same
/// summary as the generic path.
void run_flat_sphere(const SphereTargetArgs& args, const std::string& base, int level,
                     double radius, const std::string& normals, const std::string& output);

}  // namespace subdivkit::cli
