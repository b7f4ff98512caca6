#pragma once
// Output checks shared by the peer contestants (peers.cpp, peers_cgal.cpp).

#include "peers.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace subdivkit::bench::peers {

/// Faces the tetrahedron has after `level` splits of 1→`factor`.
inline std::uint64_t expected_faces(int level, int factor) {
    std::uint64_t f = 4;
    for (int i = 0; i < level; ++i) f *= static_cast<std::uint64_t>(factor);
    return f;
}

/// Checks an indexed triangle list against the unit sphere: `point(i)` returns vertex i's
/// coordinates (anything indexable by 0..2), `tris` holds three indices per triangle.
/// Closed means every directed edge occurs once and its reverse once, and V − E + F = 2.
template <class PointOf>
Check check_indexed(std::uint64_t n_vertices, const std::vector<std::uint32_t>& tris,
                    const PointOf& point, std::uint64_t want_faces) {
    Check c;
    c.faces = tris.size() / 3;
    std::vector<std::uint64_t> directed;
    directed.reserve(tris.size());
    for (std::size_t t = 0; t + 2 < tris.size(); t += 3)
        for (int k = 0; k < 3; ++k)
            directed.push_back(std::uint64_t(tris[t + k]) << 32 | tris[t + (k + 1) % 3]);
    std::sort(directed.begin(), directed.end());
    bool closed = std::adjacent_find(directed.begin(), directed.end()) == directed.end();
    for (std::size_t i = 0; closed && i < directed.size(); ++i) {
        const std::uint64_t rev = (directed[i] << 32) | (directed[i] >> 32);
        closed = std::binary_search(directed.begin(), directed.end(), rev);
    }
    const auto edges = static_cast<long long>(directed.size() / 2);
    closed = closed &&
             static_cast<long long>(n_vertices) - edges + static_cast<long long>(c.faces) == 2;
    c.closed = closed;
    for (std::uint64_t v = 0; v < n_vertices; ++v) {
        const auto& p = point(v);
        const double x = static_cast<double>(p[0]), y = static_cast<double>(p[1]),
                     z = static_cast<double>(p[2]);
        c.max_radial_error = std::max(c.max_radial_error,
                                      std::abs(std::sqrt(x * x + y * y + z * z) - 1.0));
    }
    c.ok = c.closed && c.faces == want_faces && c.max_radial_error < 1e-6;
    if (c.faces != want_faces) c.note = "wrong face count";
    else if (!c.closed) c.note = "not a closed manifold";
    else if (!(c.max_radial_error < 1e-6)) c.note = "off the sphere";
    return c;
}

}  // namespace subdivkit::bench::peers
