#include "sphere_target.h"

#include "memory_budget.h"
#include "stopwatch.h"

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/flat/error_target.h"
#include "subdivkit/flat/flat_sphere.h"
#include "subdivkit/io/gltf.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/split.h"

#include <fmt/core.h>

#include <vector>

namespace subdivkit::cli {

void add_sphere_target_options(CLI::App* cmd, SphereTargetArgs& args) {
    cmd->add_option("--max-error", args.max_error,
                    "Choose base, scheme and the smallest level whose radial deviation from the "
                    "sphere is under this (model units)");
    cmd->add_option("--max-normal-angle", args.max_normal_angle,
                    "... whose facets' normals are off the sphere's by less than this (degrees)");
    cmd->add_option("--pixels", args.pixels,
                    "... whose silhouette deviates by under half a pixel when the sphere is this "
                    "many pixels across on screen");
    cmd->add_option("--threads", args.threads, "Threads for the flat path (1 or 2; same output)")
        ->capture_default_str();
    cmd->add_flag("--generic", args.generic,
                  "Build through the OpenMesh operators even where the flat path applies");
}

void apply_sphere_target(const CLI::App* cmd, const SphereTargetArgs& args, double radius,
                         std::string& scheme, std::string& base, int& level) {
    if (!args.max_error && !args.max_normal_angle && !args.pixels) return;
    if (cmd->count("--level"))
        core::fail<core::InvalidInput>("--level cannot be combined with --max-error, "
                                       "--max-normal-angle or --pixels (they choose the level)");
    flat::ErrorTarget target;
    if (args.max_error) {
        if (!(*args.max_error > 0.0))
            core::fail<core::InvalidInput>("--max-error ", *args.max_error, " is not positive");
        target.max_radial = *args.max_error / radius;
    }
    target.max_normal_deg = args.max_normal_angle;
    target.pixels = args.pixels;
    std::vector<shapes::Base> bases{shapes::Base::tetrahedron, shapes::Base::octahedron,
                                    shapes::Base::icosahedron};
    std::vector<subdiv::Scheme> schemes{subdiv::Scheme::midpoint, subdiv::Scheme::centroid,
                                        subdiv::Scheme::incenter};
    if (cmd->count("--base")) bases = {shapes::parse_base(base)};
    if (cmd->count("--scheme")) schemes = {subdiv::parse_scheme(scheme)};
    const auto c = flat::choose_sphere(target, bases, schemes, 15);
    scheme = subdiv::to_string(c.scheme);
    base = shapes::to_string(c.base);
    level = c.level;
    fmt::print("target: chose {} {} level {} ({} faces): radial error {:.3g} ({:.3g} of the "
               "radius), facet angle {:.3g} degrees{}\n",
               base, scheme, level, c.faces, c.error.radial * radius, c.error.radial,
               c.error.normal_deg, c.error.estimated ? " (extrapolated)" : "");
}

bool flat_path_applies(const SphereTargetArgs& args, const std::string& scheme,
                       const std::string& normals) {
    return !args.generic && scheme == "midpoint" && (normals == "analytic" || normals == "none");
}

void run_flat_sphere(const SphereTargetArgs& args, const std::string& base, int level,
                     double radius, const std::string& normals, const std::string& output) {
    if (args.threads < 1) core::fail<core::InvalidInput>("--threads ", args.threads, " is not >= 1");
    const flat::FlatSphereOptions opts{.base = shapes::parse_base(base),
                                       .level = level,
                                       .sphere = {{0, 0, 0}, radius},
                                       .normals = normals == "analytic",
                                       .threads = args.threads};
    if (level > flat::max_flat_level(opts.base))
        core::fail<core::InvalidInput>("level ", level, " from the ", base,
                                       " has more vertices than glTF's uint32 indices can address "
                                       "(deepest: ", flat::max_flat_level(opts.base), ")");
    const auto size = flat::flat_sphere_size(opts);
    require_memory(size.peak_bytes, fmt::format("midpoint level {} ({} faces)", level, size.faces));

    Stopwatch clock;
    core::MeshBuffers buffers;
    flat::flat_sphere(opts, buffers);
    const double t_build = clock.lap();
    io::write_gltf(output, buffers);
    const double t_write = clock.lap();

    fmt::print("wrote {}: midpoint scheme, level {}, base {}, {} normals, radius {}\n", output,
               level, base, normals, radius);
    fmt::print("  buffer: {} vertices, {} triangles (flat path, {} thread{})\n",
               buffers.vertex_count(), buffers.triangle_count(), args.threads,
               args.threads == 1 ? "" : "s");
    fmt::print("  time:   buffers {:.3f} ms, write {:.3f} ms\n", t_build, t_write);
}

}  // namespace subdivkit::cli
