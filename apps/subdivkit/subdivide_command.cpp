// subdivkit subdivide: a glTF model's triangles, welded, refined by one of the generic
// operators (midpoint 1→4, centroid or incenter 1→3, √3) with UVs and colours per corner,
// optionally projected onto a sphere, given vertex normals and written as glTF; the work is
// convert::subdivide_model's (Python calls the same).

#include "commands.h"
#include "gltf_input.h"
#include "interrupt.h"

#include "subdivkit/convert/subdivide_model.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <memory>
#include <string>

namespace subdivkit::cli {

namespace {

struct SubdivideArgs {
    convert::SubdivideRequest request;
    std::string input, output;
    GltfInputArgs gltf;
};

void run_subdivide(SubdivideArgs& args) {
    auto& req = args.request;
    req.input = args.input;
    req.output = args.output;
    req.read = args.gltf.options();
    convert::SubdivideReport r;
    {
        const PendingOutput pending(req.output);
        r = convert::subdivide_model(req);
    }
    print_gltf_warnings(args.input, r.warnings);
    std::string carried;
    for (const auto& a : r.attributes) carried += (carried.empty() ? "" : ", ") + a;
    fmt::print(
        "wrote {}: {} x{}{}, {} -> {} triangles, {} -> {} vertices, {} normals, {}\n", args.output,
        req.scheme, req.levels,
        req.project != "none" ? fmt::format(", projected on the sphere {}", req.project) : "",
        r.file_triangles, r.out_triangles, r.welded_vertices, r.out_vertices, req.normals,
        r.boundary_edges == 0 ? "closed" : fmt::format("{} boundary edges", r.boundary_edges));
    fmt::print("  welded: {} vertices of equal position merged ({} in the file); per corner: {}\n",
               r.merged, r.file_vertices, carried.empty() ? "nothing" : carried);
    fmt::print(
        "  time:   read {:.3f} ms, subdivide {:.3f} ms, normals {:.3f} ms, write {:.3f} ms\n",
        r.read_ms, r.subdivide_ms, r.normals_ms, r.write_ms);
}

}  // namespace

void add_subdivide_command(CLI::App& app) {
    auto args = std::make_shared<SubdivideArgs>();
    auto* cmd = app.add_subcommand(
        "subdivide", "Refine a glTF/GLB model with a subdivision operator and write it as glTF");
    cmd->add_option("input", args->input, "Input model, .glb or .gltf")->required();
    cmd->add_option("--scheme", args->request.scheme,
                    "midpoint (1->4), centroid or incenter (1->3), or sqrt3")
        ->capture_default_str();
    cmd->add_option("--levels", args->request.levels, "Number of refinement steps")
        ->capture_default_str();
    cmd->add_option("--project", args->request.project,
                    "Place new vertices: none, sphere (unit sphere) or sphere:CX,CY,CZ,R")
        ->capture_default_str();
    cmd->add_option(
           "--normals", args->request.normals,
           "Vertex normals: uniform, area, angle, max (fresh), keep (the file's, per corner), or none")
        ->capture_default_str();
    cmd->add_option("-o,--output", args->output, "Output .glb or .gltf")->required();
    add_gltf_input_options(cmd, args->gltf);
    cmd->callback([args] { run_subdivide(*args); });
}

}  // namespace subdivkit::cli
