// subdivkit subdivide: a glTF model's triangles, welded, refined by one of the generic
// operators (midpoint 1→4, centroid or incenter 1→3, √3), optionally projected onto a sphere,
// given fresh vertex normals and written as glTF.

#include "commands.h"
#include "gltf_input.h"
#include "interrupt.h"

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/core/stopwatch.h"
#include "subdivkit/io/gltf.h"
#include "subdivkit/normals/face_average.h"
#include "subdivkit/subdiv/sqrt3.h"
#include "subdivkit/subdiv/subdivide.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <array>
#include <charconv>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace subdivkit::cli {

namespace {

struct SubdivideArgs {
    std::string input, output;
    std::string scheme = "midpoint";
    int levels = 1;
    std::string project = "none";
    std::string normals = "angle";
    GltfInputArgs gltf;
};

/// Output triangles above this are refused before anything is allocated.
constexpr std::uint64_t kMaxTriangles = std::uint64_t{1} << 26;

/// "none", "sphere" (the unit sphere) or "sphere:cx,cy,cz,r".
std::optional<core::Sphere> parse_projection(const std::string& text) {
    if (text == "none") return std::nullopt;
    if (text == "sphere") return core::unit_sphere();
    constexpr std::string_view prefix = "sphere:";
    const auto bad = [&] {
        core::fail<core::InvalidInput>("--project \"", text,
                                       "\" is not none, sphere or sphere:CX,CY,CZ,R (e.g. sphere:0,0,0,2)");
    };
    if (text.rfind(prefix, 0) != 0) bad();
    std::array<double, 4> v{};
    std::string_view rest = std::string_view(text).substr(prefix.size());
    for (std::size_t k = 0; k < 4; ++k) {
        const auto comma = rest.find(',');
        const std::string_view part = rest.substr(0, comma);
        const auto r = std::from_chars(part.data(), part.data() + part.size(), v[k]);
        if (r.ec != std::errc() || r.ptr != part.data() + part.size()) bad();
        if ((k < 3) != (comma != std::string_view::npos)) bad();
        rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    }
    return core::Sphere{{v[0], v[1], v[2]}, v[3]};
}

/// The triangles with vertices of equal position merged (glTF splits a vertex wherever its
/// normal or UV changes): the operators must see one connected surface, or a closed model
/// would be refined as separate open patches. Vertices no triangle uses are left out.
core::MeshBuffers welded(const core::MeshBuffers& in, std::size_t& merged) {
    core::MeshBuffers out;
    std::map<std::array<float, 3>, std::uint32_t> index;
    constexpr auto unset = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> remap(in.vertex_count(), unset);
    std::size_t used = 0;
    out.indices.reserve(in.indices.size());
    for (auto v : in.indices) {
        if (remap[v] == unset) {
            const std::array<float, 3> p{in.positions[3 * v], in.positions[3 * v + 1], in.positions[3 * v + 2]};
            const auto [it, added] = index.emplace(p, static_cast<std::uint32_t>(out.vertex_count()));
            if (added) out.positions.insert(out.positions.end(), p.begin(), p.end());
            remap[v] = it->second;
            ++used;
        }
        out.indices.push_back(remap[v]);
    }
    merged = used - out.vertex_count();
    return out;
}

template <class Project>
void refine(core::TriMesh& mesh, const std::string& scheme, int levels, const Project& project) {
    if (scheme == "sqrt3") {
        subdiv::sqrt3_subdivide(mesh, levels, project);
    } else {
        subdiv::subdivide(mesh, subdiv::parse_scheme(scheme), levels, project);
    }
}

void run_subdivide(const SubdivideArgs& args) {
    if (args.output.empty()) core::fail<core::InvalidInput>("subdivide: give the output file with -o");
    if (args.levels < 0) core::fail<core::InvalidInput>("--levels ", args.levels, " is negative");
    if (args.scheme != "sqrt3") (void)subdiv::parse_scheme(args.scheme);  // names the accepted ones
    const auto projection = parse_projection(args.project);
    std::optional<normals::Weighting> weighting;
    if (args.normals != "none") weighting = normals::parse_weighting(args.normals);

    core::Stopwatch clock;
    auto read = io::read_gltf_mesh(args.input, args.gltf.options());
    print_gltf_warnings(args.input, read.warnings);
    std::size_t merged = 0;
    const auto surface = welded(read.buffers, merged);
    const double read_ms = clock.lap();

    // The counts the levels give, checked before anything is allocated.
    const std::uint64_t faces_in = surface.triangle_count();
    std::uint64_t faces_out = faces_in;
    const std::uint64_t factor = args.scheme == "midpoint" ? 4 : 3;
    for (int l = 0; l < args.levels; ++l) {
        if (faces_out > kMaxTriangles / factor)
            core::fail<core::InvalidInput>("subdivide: ", args.levels, " levels of ", args.scheme, " turn ", faces_in,
                                           " triangles into more than ", kMaxTriangles, ", the command's limit");
        faces_out *= factor;
    }

    auto mesh = core::from_arrays<core::TriMesh>(std::span<const float>(surface.positions),
                                                 std::span<const std::uint32_t>(surface.indices));
    if (projection) {
        refine(mesh, args.scheme, args.levels, subdiv::SphereProjection(*projection));
    } else {
        refine(mesh, args.scheme, args.levels, subdiv::NoProjection{});
    }
    const double subdivide_ms = clock.lap();
    std::vector<core::Vec3> vertex_normals;
    if (weighting) vertex_normals = normals::vertex_normals(mesh, *weighting);
    const auto out = core::to_indexed_buffers(mesh, vertex_normals);
    const double normals_ms = clock.lap();
    {
        const PendingOutput pending(args.output);
        io::write_gltf(args.output, out, {.material = read.material.value_or(scene::Material{}), .embed_buffers = false});
    }
    const double write_ms = clock.lap();
    std::size_t boundary = 0;
    for (auto e : mesh.edges()) boundary += mesh.is_boundary(e);
    fmt::print("wrote {}: {} x{}{}, {} -> {} triangles, {} -> {} vertices, {} normals, {}\n", args.output,
               args.scheme, args.levels, projection ? fmt::format(", projected on the sphere {}", args.project) : "",
               read.buffers.triangle_count(), out.triangle_count(), surface.vertex_count(), out.vertex_count(),
               args.normals, boundary == 0 ? "closed" : fmt::format("{} boundary edges", boundary));
    fmt::print("  welded: {} vertices of equal position merged ({} in the file)\n", merged,
               read.buffers.vertex_count());
    fmt::print("  time:   read {:.3f} ms, subdivide {:.3f} ms, normals {:.3f} ms, write {:.3f} ms\n", read_ms,
               subdivide_ms, normals_ms, write_ms);
}

}  // namespace

void add_subdivide_command(CLI::App& app) {
    auto args = std::make_shared<SubdivideArgs>();
    auto* cmd = app.add_subcommand("subdivide", "Refine a glTF/GLB model with a subdivision operator and write it as glTF");
    cmd->add_option("input", args->input, "Input model, .glb or .gltf")->required();
    cmd->add_option("--scheme", args->scheme, "midpoint (1->4), centroid or incenter (1->3), or sqrt3")
        ->capture_default_str();
    cmd->add_option("--levels", args->levels, "Number of refinement steps")->capture_default_str();
    cmd->add_option("--project", args->project,
                    "Place new vertices: none, sphere (unit sphere) or sphere:CX,CY,CZ,R")->capture_default_str();
    cmd->add_option("--normals", args->normals, "Vertex normals: uniform, area, angle, max, or none")
        ->capture_default_str();
    cmd->add_option("-o,--output", args->output, "Output .glb or .gltf")->required();
    add_gltf_input_options(cmd, args->gltf);
    cmd->callback([args] { run_subdivide(*args); });
}

}  // namespace subdivkit::cli
