// subdivide_model: read, weld, refine with corner attributes, normals, write.

#include "subdivkit/convert/subdivide_model.h"

#include "subdivkit/core/corners.h"
#include "subdivkit/core/error.h"
#include "subdivkit/core/stopwatch.h"
#include "subdivkit/io/gltf_scene.h"
#include "subdivkit/normals/face_average.h"
#include "subdivkit/subdiv/sqrt3.h"
#include "subdivkit/subdiv/subdivide.h"

#include <array>
#include <charconv>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string_view>

namespace subdivkit::convert {

namespace {

/// "none", "sphere" (the unit sphere) or "sphere:cx,cy,cz,r".
std::optional<core::Sphere> parse_projection(const std::string& text) {
    if (text == "none") return std::nullopt;
    if (text == "sphere") return core::unit_sphere();
    constexpr std::string_view prefix = "sphere:";
    const auto bad = [&] {
        core::fail<core::InvalidInput>(
            "--project \"", text,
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

template <class Project>
void refine(core::TriMesh& mesh, const std::string& scheme, int levels, const Project& project,
            const core::CornerAttributes* corners) {
    if (scheme == "sqrt3") {
        subdiv::sqrt3_subdivide(mesh, levels, project, corners);
    } else {
        subdiv::subdivide(mesh, subdiv::parse_scheme(scheme), levels, project, {}, corners);
    }
}

}  // namespace

core::MeshBuffers weld_positions(const core::MeshBuffers& in, std::size_t& merged) {
    core::MeshBuffers out;
    std::map<std::array<float, 3>, std::uint32_t> index;
    constexpr auto unset = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> remap(in.vertex_count(), unset);
    std::size_t used = 0;
    out.indices.reserve(in.indices.size());
    for (auto v : in.indices) {
        if (remap[v] == unset) {
            const std::array<float, 3> p{in.positions[3 * v], in.positions[3 * v + 1],
                                         in.positions[3 * v + 2]};
            const auto [it, added] = index.emplace(p,
                                                   static_cast<std::uint32_t>(out.vertex_count()));
            if (added) out.positions.insert(out.positions.end(), p.begin(), p.end());
            remap[v] = it->second;
            ++used;
        }
        out.indices.push_back(remap[v]);
    }
    merged = used - out.vertex_count();
    return out;
}

SubdivideReport subdivide_model(const SubdivideRequest& req) {
    if (req.output.empty())
        core::fail<core::InvalidInput>("subdivide: give the output file with -o");
    if (req.levels < 0) core::fail<core::InvalidInput>("--levels ", req.levels, " is negative");
    if (req.scheme != "sqrt3") (void)subdiv::parse_scheme(req.scheme);  // names the accepted ones
    const auto projection = parse_projection(req.project);
    std::optional<normals::Weighting> weighting;
    const bool keep_normals = req.normals == "keep";
    if (req.normals != "none" && !keep_normals) weighting = normals::parse_weighting(req.normals);
    io::check_gltf_path(req.output);

    SubdivideReport report;
    core::Stopwatch clock;
    auto read = io::read_gltf_mesh(req.input, req.read);
    report.warnings = read.warnings;
    report.file_vertices = read.buffers.vertex_count();
    report.file_triangles = read.buffers.triangle_count();
    if (keep_normals && !read.buffers.has_normals())
        core::fail<core::InvalidInput>("subdivide: --normals keep, but ", req.input,
                                       " has no normals");
    const auto surface = weld_positions(read.buffers, report.merged);
    report.welded_vertices = surface.vertex_count();
    report.read_ms = clock.lap();

    // The counts the levels give, checked before anything is allocated.
    const std::uint64_t faces_in = surface.triangle_count();
    std::uint64_t faces_out = faces_in;
    const std::uint64_t factor = req.scheme == "midpoint" ? 4 : 3;
    for (int l = 0; l < req.levels; ++l) {
        if (faces_out > kMaxTriangles / factor)
            core::fail<core::InvalidInput>("subdivide: ", req.levels, " levels of ", req.scheme,
                                           " turn ", faces_in, " triangles into more than ",
                                           kMaxTriangles, ", the command's limit");
        faces_out *= factor;
    }

    auto mesh = core::from_arrays<core::TriMesh>(std::span<const float>(surface.positions),
                                                 std::span<const std::uint32_t>(surface.indices));
    const auto corners = core::add_corner_attributes(mesh, read.buffers, surface.indices,
                                                     keep_normals);
    for (const auto& a : corners) report.attributes.push_back(a.name);
    if (projection) {
        refine(mesh, req.scheme, req.levels, subdiv::SphereProjection(*projection), &corners);
    } else {
        refine(mesh, req.scheme, req.levels, subdiv::NoProjection{}, &corners);
    }
    report.subdivide_ms = clock.lap();
    std::vector<core::Vec3> vertex_normals;
    if (weighting) vertex_normals = normals::vertex_normals(mesh, *weighting);
    const auto out = core::to_corner_buffers(mesh, corners, vertex_normals);
    report.normals_ms = clock.lap();
    // The material as `render` shows the input: our Phong extras, else the first drawn
    // primitive's PBR material mapped to Phong (not a default white).
    const scene::Material material = read.material
                                         ? *read.material
                                         : io::read_gltf_scene(req.input, {}, req.read).material;
    io::write_gltf(req.output, out, {.material = material, .embed_buffers = false});
    report.write_ms = clock.lap();
    report.out_vertices = out.vertex_count();
    report.out_triangles = out.triangle_count();
    for (auto e : mesh.edges()) report.boundary_edges += mesh.is_boundary(e);
    return report;
}

}  // namespace subdivkit::convert
