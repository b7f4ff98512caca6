#include "subdivkit/sphere/pipeline.h"

#include "subdivkit/core/error.h"
#include "subdivkit/core/stopwatch.h"
#include "subdivkit/memory/budget.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/normals/face_average.h"
#include "subdivkit/sphere/base.h"
#include "subdivkit/sphere/direct.h"
#include "subdivkit/sphere/direct_normals.h"
#include "subdivkit/subdiv/subdivide.h"

#include <cmath>
#include <cstdint>
#include <sstream>

namespace subdivkit::sphere {

namespace {

constexpr Normals kNormals[] = {Normals::analytic, Normals::uniform, Normals::area, Normals::angle,
                                Normals::max,      Normals::flat,    Normals::none};

/// The face-average weighting of a weighted method.
normals::Weighting weighting_of(Normals n) {
    switch (n) {
        case Normals::area: return normals::Weighting::area;
        case Normals::angle: return normals::Weighting::angle;
        case Normals::max: return normals::Weighting::max;
        default: return normals::Weighting::uniform;
    }
}

bool is_face_average(Normals n) {
    return n == Normals::uniform || n == Normals::area || n == Normals::angle || n == Normals::max;
}

}  // namespace

DirectOptions direct_options(const Plan& p) {
    return {.base = p.base,
            .level = p.level,
            .sphere = p.sphere(),
            .normals = p.normals == Normals::analytic,
            .threads = p.threads};
}

bool streams(const Plan& p) { return p.path == Path::direct && !is_face_average(p.normals); }

std::string_view to_string(Normals normals) {
    switch (normals) {
        case Normals::analytic: return "analytic";
        case Normals::uniform: return "uniform";
        case Normals::area: return "area";
        case Normals::angle: return "angle";
        case Normals::max: return "max";
        case Normals::flat: return "flat";
        case Normals::none: return "none";
    }
    return "?";
}

Normals parse_normals(std::string_view name) {
    for (Normals n : kNormals)
        if (name == to_string(n)) return n;
    std::ostringstream names;
    for (Normals n : kNormals) names << (n == kNormals[0] ? "" : ", ") << to_string(n);
    core::fail<core::InvalidInput>("unknown normals '", name, "' (expected ", names.str(), ")");
}

std::string_view to_string(Path path) { return path == Path::direct ? "direct" : "generic"; }

bool direct_path_applies(subdiv::Scheme scheme, Normals normals, bool force_generic) {
    return !force_generic && scheme == subdiv::Scheme::midpoint && normals != Normals::flat;
}

Plan plan(const Request& r) {
    if (!(r.radius > 0.0) || !std::isfinite(r.radius))
        core::fail<core::InvalidInput>("sphere: radius ", r.radius, " is not a positive number");
    if (r.level && *r.level < 0)
        core::fail<core::InvalidInput>("sphere: level ", *r.level, " is negative");
    if (r.threads < 1)
        core::fail<core::InvalidInput>("sphere: threads ", r.threads, " is not >= 1");

    Plan p;
    p.normals = r.normals;
    p.radius = r.radius;
    p.threads = r.threads;
    if (r.max_error || r.max_normal_angle || r.pixels) {
        if (r.level)
            core::fail<core::InvalidInput>(
                "sphere: a level cannot be combined with an error "
                "target (max error, max normal angle, pixels choose it)");
        ErrorTarget target;
        if (r.max_error) {
            if (!(*r.max_error > 0.0) || !std::isfinite(*r.max_error))
                core::fail<core::InvalidInput>("sphere: max error ", *r.max_error,
                                               " is not a positive number");
            target.max_radial = *r.max_error / r.radius;
        }
        target.max_normal_deg = r.max_normal_angle;
        target.pixels = r.pixels;
        std::vector<shapes::Base> bases{shapes::Base::tetrahedron, shapes::Base::octahedron,
                                        shapes::Base::icosahedron};
        std::vector<subdiv::Scheme> schemes{subdiv::Scheme::midpoint, subdiv::Scheme::centroid,
                                            subdiv::Scheme::incenter};
        if (r.base) bases = {*r.base};
        if (r.scheme) schemes = {*r.scheme};
        p.target = choose_refinement(target, bases, schemes, 15);
        p.scheme = p.target->scheme;
        p.base = p.target->base;
        p.level = p.target->level;
    } else {
        p.scheme = r.scheme.value_or(kDefaultScheme);
        p.base = r.base.value_or(kDefaultBase);
        p.level = r.level.value_or(kDefaultLevel);
    }
    p.path = direct_path_applies(p.scheme, p.normals, r.force_generic) ? Path::direct
                                                                       : Path::generic;
    p.counts = level_counts(p.scheme, p.base, p.level);
    p.buffer_vertices = p.normals == Normals::flat ? 3 * p.counts.faces : p.counts.vertices;

    // Limits first (they do not depend on the machine), then the memory budget.
    const auto describe = [&] {
        std::ostringstream s;
        s << subdiv::to_string(p.scheme) << " level " << p.level << " from the "
          << shapes::to_string(p.base) << " (" << p.counts.faces << " faces)";
        return s.str();
    };
    if (p.path == Path::direct) {
        const auto opts = direct_options(p);
        if (p.level > max_direct_level(p.base))
            core::fail<core::InvalidInput>("sphere: ", describe(),
                                           " has more vertices than glTF's "
                                           "uint32 indices can address (deepest: level ",
                                           max_direct_level(p.base), ")");
        p.peak_bytes = direct_size(opts).peak_bytes;
        // A face average holds the double points and sums besides the float normals.
        if (is_face_average(p.normals)) p.peak_bytes += face_average_bytes(p.counts.vertices);
    } else {
        subdiv::detail::require_int_handles("sphere", p.counts.vertices, p.counts.edges,
                                            p.counts.faces);
        if (p.buffer_vertices > UINT32_MAX)
            core::fail<core::InvalidInput>("sphere: ", describe(), " has ", p.buffer_vertices,
                                           " buffer vertices, more than glTF's uint32 indices "
                                           "can address");
        // The mesh, its double normals, and the float buffers.
        p.peak_bytes = subdiv::estimated_mesh_bytes(p.counts, sizeof(core::TriMesh::Point)) +
                       p.counts.vertices * sizeof(OpenMesh::Vec3d) + p.buffer_vertices * 24 +
                       p.counts.faces * 12;
    }
    memory::require_available(p.peak_bytes, describe());
    return p;
}

core::MeshBuffers uniform_for_pixels(double pixels, double radius) {
    return run({.scheme = subdiv::Scheme::midpoint, .pixels = pixels, .radius = radius}).buffers;
}

core::TriMesh refined_mesh(const Plan& p) {
    auto mesh = base_mesh(p.base, p.sphere());
    subdiv::subdivide(mesh, p.scheme, p.level, subdiv::SphereProjection(p.sphere()));
    return mesh;
}

std::vector<OpenMesh::Vec3d> vertex_normals(const core::TriMesh& mesh, Normals n,
                                            const core::Sphere& sphere) {
    switch (n) {
        case Normals::none: return {};
        case Normals::flat:
            core::fail<core::InvalidInput>("vertex_normals: flat normals are per face");
        case Normals::analytic:
            return normals::analytic_normals(mesh, subdiv::SphereProjection(sphere));
        default: return normals::vertex_normals(mesh, weighting_of(n));
    }
}

core::MeshBuffers to_buffers(const core::TriMesh& mesh, Normals n, const core::Sphere& sphere) {
    if (n == Normals::flat) return core::to_unwelded_buffers(mesh, normals::face_normals(mesh));
    return core::to_indexed_buffers(mesh, vertex_normals(mesh, n, sphere));
}

Result build(const Plan& p, const core::ProgressFn& progress) {
    Result r;
    r.plan = p;
    core::Stopwatch clock;
    if (p.path == Path::direct) {
        auto opts = direct_options(p);
        opts.progress = progress;
        direct_sphere(opts, r.buffers);
        r.ms.buffers = clock.lap();
        if (is_face_average(p.normals)) {
            add_face_average_normals(opts, weighting_of(p.normals), r.buffers);
            r.ms.normals = clock.lap();
        }
        r.mesh_counts = p.counts;
        return r;
    }
    auto mesh = base_mesh(p.base, p.sphere());
    r.ms.base = clock.lap();
    subdiv::subdivide(mesh, p.scheme, p.level, subdiv::SphereProjection(p.sphere()), progress);
    r.ms.subdivide = clock.lap();
    r.mesh_counts = {mesh.n_vertices(), mesh.n_edges(), mesh.n_faces()};
    if (p.normals == Normals::flat) {
        const auto fn = normals::face_normals(mesh);
        r.ms.normals = clock.lap();
        r.buffers = core::to_unwelded_buffers(mesh, fn);
    } else {
        const auto vn = vertex_normals(mesh, p.normals, p.sphere());
        r.ms.normals = clock.lap();
        r.buffers = core::to_indexed_buffers(mesh, vn);
    }
    r.ms.buffers = clock.lap();
    return r;
}

}  // namespace subdivkit::sphere
