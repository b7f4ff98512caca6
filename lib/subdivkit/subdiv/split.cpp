#include "subdivkit/subdiv/split.h"

#include "subdivkit/core/error.h"

#include <limits>

namespace subdivkit::subdiv {

#define SUBDIVKIT_SPLIT_INSTANTIATE(Mesh, Proj)                                                 \
    template void split_1to4<Mesh, EdgeMidpoint, Proj>(Mesh&, const EdgeMidpoint&, const Proj&, \
                                                       const SplitOptions&);                    \
    template void split_1to3<Mesh, Centroid, Proj>(Mesh&, const Centroid&, const Proj&,         \
                                                   const SplitOptions&);                        \
    template void split_1to3<Mesh, Incenter, Proj>(Mesh&, const Incenter&, const Proj&,         \
                                                   const SplitOptions&);
SUBDIVKIT_SPLIT_INSTANTIATE(core::TriMesh, NoProjection)
SUBDIVKIT_SPLIT_INSTANTIATE(core::TriMesh, SphereProjection)
SUBDIVKIT_SPLIT_INSTANTIATE(core::TriMeshF, NoProjection)
SUBDIVKIT_SPLIT_INSTANTIATE(core::TriMeshF, SphereProjection)

std::string_view to_string(Scheme scheme) {
    switch (scheme) {
        case Scheme::midpoint: return "midpoint";
        case Scheme::centroid: return "centroid";
        case Scheme::incenter: return "incenter";
    }
    return "?";
}

Scheme parse_scheme(std::string_view name) {
    for (Scheme s : {Scheme::midpoint, Scheme::centroid, Scheme::incenter})
        if (name == to_string(s)) return s;
    core::fail<core::InvalidInput>("unknown scheme '", name,
                                   "' (expected midpoint, centroid or incenter)");
}

namespace {
constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();

std::uint64_t sat_add(std::uint64_t a, std::uint64_t b) { return a > kMax - b ? kMax : a + b; }
std::uint64_t sat_mul(std::uint64_t a, std::uint64_t k) {
    return a != 0 && k > kMax / a ? kMax : a * k;
}
}  // namespace

Counts refined_counts(Scheme scheme, Counts c, int levels) {
    if (levels < 0) core::fail<core::InvalidInput>("refined_counts: negative level ", levels);
    for (int i = 0; i < levels; ++i) {
        if (scheme == Scheme::midpoint)
            c = {sat_add(c.vertices, c.edges), sat_add(sat_mul(c.edges, 2), sat_mul(c.faces, 3)),
                 sat_mul(c.faces, 4)};
        else
            c = {sat_add(c.vertices, c.faces), sat_add(c.edges, sat_mul(c.faces, 3)),
                 sat_mul(c.faces, 3)};
        if (c.faces == kMax) break;
    }
    return c;
}

std::uint64_t estimated_mesh_bytes(const Counts& c, std::size_t point_bytes) {
    // ArrayKernel: a vertex holds its halfedge (4 bytes) and its point; an edge holds two
    // halfedges of (face, target, next, prev) = 16 bytes each; a face holds one halfedge.
    return sat_add(sat_add(sat_mul(c.vertices, 4 + point_bytes), sat_mul(c.edges, 32)),
                   sat_mul(c.faces, 4));
}

}  // namespace subdivkit::subdiv
