#include "subdivkit/sphere/direct_normals.h"

#include "subdivkit/core/error.h"
#include "subdivkit/sphere/base.h"
#include "subdivkit/subdiv/projectors.h"
#include "subdivkit/subdiv/rules.h"

namespace subdivkit::sphere {

std::vector<core::Vec3> direct_points(const DirectOptions& opts,
                                      std::span<const std::uint32_t> triangles) {
    const int levels = opts.level;
    if (levels < 0) core::fail<core::InvalidInput>("direct_points: level ", levels, " is negative");
    const auto last = level_counts(subdiv::Scheme::midpoint, opts.base, levels);
    if (triangles.size() != 3 * last.faces)
        core::fail<core::InvalidInput>("direct_points: ", triangles.size(), " indices for a level ",
                                       levels, " sphere of ", last.faces, " faces");
    const subdiv::SphereProjection project(opts.sphere);
    std::vector<core::Vec3> pos(last.vertices);
    const auto base = base_mesh(opts.base, opts.sphere);
    for (auto v : base.vertices()) pos[v.idx()] = base.point(v);
    const std::uint32_t* idx = triangles.data();

    std::uint64_t nv = base.n_vertices(), nf = base.n_faces();
    for (int l = 0; l < levels; ++l) {
        const std::uint64_t next_nv =
            level_counts(subdiv::Scheme::midpoint, opts.base, l + 1).vertices;
        const int down = 2 * (levels - l);  // level-l face f covers last-level faces f << down
        // Corner k of face f of level j < levels: corner 0 of its child k, down to the last
        // level, where it is the third index of its triangle.
        const auto corner = [&](int j, std::uint64_t f, int k) {
            const int d = 2 * (levels - j);
            return idx[3 * ((f << d) + (std::uint64_t(k) << (d - 2))) + 2];
        };
        for (std::uint64_t f = 0; f < nf; ++f) {
            std::uint32_t r[3], m[3];
            for (int k = 0; k < 3; ++k) {
                r[k] = corner(l, f, k);
                // The midpoints m_k are the corners of the centre child 4f + 3; on the last
                // level its triangle is (m_1, m_2, m_0).
                m[k] = l + 1 < levels ? corner(l + 1, 4 * f + 3, k)
                                      : idx[3 * ((f << down) + 3) + std::size_t((k + 2) % 3)];
            }
            for (int k = 0; k < 3; ++k) {
                if (r[k] >= nv || m[k] < nv || m[k] >= next_nv)
                    core::fail<core::InvalidInput>("direct_points: face ", f, " of level ", l,
                                                   " has corner ", r[k], " and midpoint ", m[k],
                                                   ", not vertices of levels ", l, " and ", l + 1);
                const std::uint32_t a = r[k], b = r[(k + 1) % 3];
                if (a < b) pos[m[k]] = project(subdiv::EdgeMidpoint{}(pos[a], pos[b]));
            }
        }
        nv = next_nv;
        nf *= 4;
    }
    return pos;
}

std::uint64_t face_average_bytes(std::uint64_t vertices) {
    return vertices * (3 * sizeof(float) + 2 * sizeof(core::Vec3));
}

void add_face_average_normals(const DirectOptions& opts, normals::Weighting weighting,
                              core::MeshBuffers& out) {
    const auto points = direct_points(opts, out.indices);
    out.normals.resize(3 * points.size());
    normals::vertex_normals(points, out.indices, weighting, out.normals);
}

}  // namespace subdivkit::sphere
