// Scene assembly: objects → world-space triangle meshes. The transform of an object is
//     world = scene.model_matrix · object.model_matrix · placement
// (SCENE_FORMAT.md Part 2: the object's matrix applies after its own placement and before the
// top-level one); a sphere's placement is translate(center) · scale(radius) of the unit
// sphere. Normals go through the inverse transpose of the upper 3×3 and are renormalised.

#include "subdivkit/assembly/assembly.h"

#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/normals/face_average.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/projectors.h"
#include "subdivkit/subdiv/subdivide.h"

#include <array>
#include <cmath>
#include <string>
#include <utility>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace subdivkit::assembly {

namespace {

using glm::dvec3;

/// Runs `fn`, turning its InvalidInput or IOError into an InvalidInput prefixed with `path`.
template <class F>
auto at_key(const std::string& path, F&& fn) {
    try {
        return fn();
    } catch (const core::InvalidInput& e) {
        core::fail<core::InvalidInput>(path, ": ", e.what());
    } catch (const core::IOError& e) {
        core::fail<core::InvalidInput>(path, ": ", e.what());
    }
}

void check_budget(std::uint64_t triangles, std::uint64_t budget, const std::string& path,
                  const std::string& what) {
    if (triangles > budget)
        core::fail<core::InvalidInput>(path, ": ", what, " gives ", triangles,
                                       " triangles, over the scene's remaining budget of ", budget);
}

/// The unit sphere of `g` (scheme, base, level, normals), before its placement.
core::MeshBuffers unit_sphere(const scene::SphereGeometry& g, const std::string& path,
                              std::uint64_t budget) {
    const auto scheme = at_key(path + ".scheme", [&] { return subdiv::parse_scheme(g.scheme); });
    const auto base = at_key(path + ".base", [&] { return shapes::parse_base(g.base); });
    const bool flat = g.normals == "flat", analytic = g.normals == "analytic",
               none = g.normals == "none";
    const auto weighting = flat || analytic || none
                               ? normals::Weighting::uniform
                               : at_key(path + ".normals",
                                        [&] { return normals::parse_weighting(g.normals); });
    const auto& solid = shapes::solid_data(base);
    const subdiv::Counts c0{solid.vertices.size(),
                            solid.vertices.size() + solid.triangles.size() - 2,
                            solid.triangles.size()};
    check_budget(subdiv::refined_counts(scheme, c0, g.level).faces, budget, path + ".level",
                 "level " + std::to_string(g.level));

    const subdiv::SphereProjection sphere(core::unit_sphere());
    auto mesh = shapes::make_solid(base);
    subdiv::subdivide(mesh, scheme, g.level, sphere);
    if (flat) return core::to_unwelded_buffers(mesh, normals::face_normals(mesh));
    if (none) return core::to_indexed_buffers(mesh);
    const auto vn = analytic ? normals::analytic_normals(mesh, sphere)
                             : normals::vertex_normals(mesh, weighting);
    return core::to_indexed_buffers(mesh, vn);
}

/// A bilinear grid over four corners, n × n cells of two triangles, counter-clockwise as the
/// corners are, every vertex carrying the quad's (Newell) normal.
void append_grid(core::MeshBuffers& out, const std::array<dvec3, 4>& c, int n) {
    dvec3 normal(0.0);
    for (std::size_t i = 0; i < 4; ++i) normal += glm::cross(c[i], c[(i + 1) % 4]);
    normal = glm::normalize(normal);
    const auto first = static_cast<std::uint32_t>(out.vertex_count());
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double u = static_cast<double>(i) / n, v = static_cast<double>(j) / n;
            const dvec3 p = (1 - u) * (1 - v) * c[0] + u * (1 - v) * c[1] + u * v * c[2] +
                            (1 - u) * v * c[3];
            for (int k = 0; k < 3; ++k) {
                out.positions.push_back(static_cast<float>(p[k]));
                out.normals.push_back(static_cast<float>(normal[k]));
            }
        }
    const auto row = static_cast<std::uint32_t>(n + 1);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const std::uint32_t a = first + static_cast<std::uint32_t>(j) * row +
                                    static_cast<std::uint32_t>(i);
            const std::uint32_t b = a + 1, d = a + row, e = d + 1;
            out.indices.insert(out.indices.end(), {a, b, e, a, e, d});
        }
}

core::MeshBuffers box_buffers(const scene::BoxGeometry& g, int n) {
    const dvec3 lo = g.min, hi = g.max;
    core::MeshBuffers out;
    // Each face: its four corners and the outward axis; reordered so they run counter-clockwise
    // seen from outside (or inside, for an inward box).
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side) {
            const int a = (axis + 1) % 3, b = (axis + 2) % 3;
            std::array<dvec3, 4> c;
            for (int k = 0; k < 4; ++k) {
                dvec3 p;
                p[axis] = side ? hi[axis] : lo[axis];
                p[a] = (k == 1 || k == 2) ? hi[a] : lo[a];
                p[b] = (k >= 2) ? hi[b] : lo[b];
                c[static_cast<std::size_t>(k)] = p;
            }
            dvec3 outward(0.0);
            outward[axis] = side ? 1.0 : -1.0;
            const bool ccw = glm::dot(glm::cross(c[1] - c[0], c[3] - c[0]), outward) > 0.0;
            if (ccw == g.inward) std::swap(c[1], c[3]);
            append_grid(out, c, n);
        }
    return out;
}

core::MeshBuffers quad_buffers(const scene::QuadGeometry& g, int n) {
    core::MeshBuffers out;
    append_grid(out, g.corners, n);
    return out;
}

/// Applies `m` to positions and its inverse transpose to normals (renormalised).
void transform(core::MeshBuffers& mesh, const glm::dmat4& m, const std::string& path) {
    const glm::dmat3 nm = glm::transpose(glm::inverse(glm::dmat3(m)));
    for (std::size_t i = 0; i + 2 < mesh.positions.size(); i += 3) {
        const glm::dvec4 p = m * glm::dvec4(mesh.positions[i], mesh.positions[i + 1],
                                            mesh.positions[i + 2], 1.0);
        if (!(p.w != 0.0) || !std::isfinite(p.x / p.w) || !std::isfinite(p.y / p.w) ||
            !std::isfinite(p.z / p.w))
            core::fail<core::InvalidInput>(path, ": vertex ", i / 3,
                                           " leaves the finite range under the model matrices");
        for (int k = 0; k < 3; ++k)
            mesh.positions[i + static_cast<std::size_t>(k)] = static_cast<float>(p[k] / p.w);
    }
    for (std::size_t i = 0; i + 2 < mesh.normals.size(); i += 3) {
        const dvec3 n = nm * dvec3(mesh.normals[i], mesh.normals[i + 1], mesh.normals[i + 2]);
        const double len = glm::length(n);
        for (int k = 0; k < 3; ++k)
            mesh.normals[i + static_cast<std::size_t>(k)] = len > 0.0
                                                                ? static_cast<float>(n[k] / len)
                                                                : 0.0f;
    }
}

}  // namespace

Object assemble_object(const scene::SceneObject& o, const scene::Scene& scene,
                       const AssemblyOptions& opts) {
    const std::string& path = o.key_path.empty() ? std::string("objects[?]") : o.key_path;
    Object out;
    out.material = o.material;
    out.back_material = o.back_material;
    out.two_sided = o.two_sided;
    out.key_path = path;
    glm::dmat4 placement(1.0);
    const auto n = static_cast<std::uint64_t>(o.subdivisions);
    if (const auto* s = std::get_if<scene::SphereGeometry>(&o.geometry)) {
        out.mesh = unit_sphere(*s, path + ".sphere", opts.max_triangles);
        placement = glm::scale(glm::translate(glm::dmat4(1.0), s->center), dvec3(s->radius));
        out.convex = true;
    } else if (const auto* q = std::get_if<scene::QuadGeometry>(&o.geometry)) {
        check_budget(2 * n * n, opts.max_triangles, path + ".subdivisions",
                     "a quad of " + std::to_string(n) + "²");
        out.mesh = quad_buffers(*q, o.subdivisions);
        out.convex = true;
    } else if (const auto* b = std::get_if<scene::BoxGeometry>(&o.geometry)) {
        check_budget(12 * n * n, opts.max_triangles, path + ".subdivisions",
                     "a box of 6 × " + std::to_string(n) + "²");
        out.mesh = box_buffers(*b, o.subdivisions);
        out.convex = !b->inward;
    } else {
        const auto& m = std::get<scene::MeshGeometry>(o.geometry);
        out.mesh = m.buffers ? *m.buffers
                             : at_key(path + ".mesh", [&] { return io::read_gltf(m.path); });
        check_budget(out.mesh.triangle_count(), opts.max_triangles, path + ".mesh",
                     m.path.string());
    }
    transform(out.mesh, scene.model_matrix * o.model_matrix * placement, path);
    return out;
}

std::vector<Object> assemble(const scene::Scene& scene, const core::MeshBuffers* model,
                             const AssemblyOptions& opts) {
    std::vector<Object> out;
    out.reserve(scene.objects.size() + (model ? 1 : 0));
    std::uint64_t left = opts.max_triangles;
    for (const auto& o : scene.objects) {
        out.push_back(assemble_object(o, scene, {.max_triangles = left}));
        left -= out.back().mesh.triangle_count();
    }
    if (model) {
        check_budget(model->triangle_count(), left, "model", "the command-line mesh");
        Object m;
        m.mesh = *model;
        transform(m.mesh, scene.model_matrix, "model");
        m.material = scene.material;
        m.back_material = scene.back_material;
        m.key_path = "model";
        out.push_back(std::move(m));
    }
    return out;
}

}  // namespace subdivkit::assembly
