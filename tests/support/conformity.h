#pragma once
// An independent conformity check of a triangle mesh, from its corner triples alone (no
// OpenMesh halfedges): closed, consistently oriented, manifold at every vertex, Euler
// characteristic, and no T-junction (no vertex lies inside an edge that is not its own).

#include <OpenMesh/Core/Geometry/VectorT.hh>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

namespace subdivkit::test {

struct Conformity {
    std::vector<std::string> problems;  ///< empty when conforming (at most a few listed)
    long long euler = 0;                ///< V − E + F over the vertices the faces use
    double signed_volume = 0.0;         ///< positive for outward orientation
    std::size_t t_junctions = 0;        ///< vertices lying inside another edge
    bool ok() const { return problems.empty(); }
    std::string summary() const {
        std::ostringstream os;
        for (const auto& p : problems) os << p << "; ";
        return os.str();
    }
};

struct ConformityOptions {
    bool closed = true;                 ///< every directed edge must have its reverse
    bool geometric_t_junctions = true;  ///< look for vertices on other edges (grid search)
    double on_edge_tolerance = 1e-9;    ///< distance to the edge, relative to its length
};

/// Checks `triangles` (vertex indices into `points`, counter-clockwise from outside).
inline Conformity check_conformity(const std::vector<OpenMesh::Vec3d>& points,
                                   const std::vector<std::array<int, 3>>& triangles,
                                   const ConformityOptions& opts = {}) {
    Conformity c;
    const auto problem = [&](const std::string& s) {
        if (c.problems.size() < 8) c.problems.push_back(s);
    };
    const int nv = static_cast<int>(points.size());
    const auto key = [](int a, int b) {
        return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
    };
    std::unordered_map<std::uint64_t, int> directed;                  // (a, b) → count
    std::vector<std::vector<std::array<int, 2>>> fan(points.size());  // per vertex: (next, prev)
    std::vector<char> used(points.size(), 0);
    for (std::size_t f = 0; f < triangles.size(); ++f) {
        const auto& t = triangles[f];
        bool bad = false;
        for (int k = 0; k < 3; ++k)
            if (t[k] < 0 || t[k] >= nv) bad = true;
        if (bad || t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
            problem("face " + std::to_string(f) + " has a bad or repeated corner");
            continue;
        }
        for (int k = 0; k < 3; ++k) {
            const int a = t[k], b = t[(k + 1) % 3], o = t[(k + 2) % 3];
            if (++directed[key(a, b)] == 2)
                problem("directed edge " + std::to_string(a) + "->" + std::to_string(b) +
                        " is used twice (inconsistent orientation or a non-manifold edge)");
            fan[a].push_back({b, o});
            used[a] = 1;
        }
        const auto &p = points[t[0]], &q = points[t[1]], &r = points[t[2]];
        c.signed_volume += OpenMesh::dot(p, OpenMesh::cross(q, r)) / 6.0;
    }
    std::size_t unpaired = 0;
    for (const auto& [k, n] : directed) {
        const int a = static_cast<int>(k >> 32), b = static_cast<int>(k & 0xffffffffu);
        if (!directed.contains(key(b, a))) {
            ++unpaired;
            if (opts.closed)
                problem("edge " + std::to_string(a) + "->" + std::to_string(b) +
                        " has no opposite (a hole or a T-junction)");
        }
    }
    // Every vertex's faces form one fan: the corners opposite it chain into a single cycle
    // (or a single path on a boundary).
    for (int v = 0; v < nv; ++v) {
        if (fan[v].empty()) continue;
        std::map<int, int> next;  // b → o for face (v, b, o)
        for (const auto& [b, o] : fan[v]) next[b] = o;
        int start = fan[v][0][0];
        if (!opts.closed) {  // start at a corner that no face points to, if any
            std::map<int, int> into;
            for (const auto& [b, o] : fan[v]) ++into[o];
            for (const auto& [b, o] : fan[v])
                if (!into.contains(b)) start = b;
        }
        std::size_t steps = 0;
        int x = start;
        while (steps <= fan[v].size()) {
            const auto it = next.find(x);
            if (it == next.end()) break;
            x = it->second;
            ++steps;
            if (x == start) break;
        }
        if (steps != fan[v].size())
            problem("vertex " + std::to_string(v) + " is not manifold (its " +
                    std::to_string(fan[v].size()) + " faces form more than one fan)");
    }
    const long long v_used = std::count(used.begin(), used.end(), 1);
    const long long edges = static_cast<long long>(directed.size() + unpaired) / 2;
    c.euler = v_used - edges + static_cast<long long>(triangles.size());

    if (opts.geometric_t_junctions && !triangles.empty()) {
        // Vertices in a uniform grid of cell ≈ the mean edge length; each edge looks at the
        // cells its bounding box covers.
        double mean = 0.0;
        for (const auto& t : triangles) mean += (points[t[1]] - points[t[0]]).norm();
        mean /= static_cast<double>(triangles.size());
        const double cell = mean > 0.0 ? mean : 1.0;
        const auto cell_of = [&](const OpenMesh::Vec3d& p) {
            return std::array<long long, 3>{static_cast<long long>(std::floor(p[0] / cell)),
                                            static_cast<long long>(std::floor(p[1] / cell)),
                                            static_cast<long long>(std::floor(p[2] / cell))};
        };
        std::map<std::array<long long, 3>, std::vector<int>> grid;
        for (int v = 0; v < nv; ++v)
            if (used[v]) grid[cell_of(points[v])].push_back(v);
        for (const auto& [k, n] : directed) {
            const int a = static_cast<int>(k >> 32), b = static_cast<int>(k & 0xffffffffu);
            if (a > b && directed.contains(key(b, a))) continue;  // each edge once
            const auto &pa = points[a], &pb = points[b];
            const double len = (pb - pa).norm();
            auto lo = cell_of(pa), hi = cell_of(pb);
            for (int i = 0; i < 3; ++i)
                if (lo[i] > hi[i]) std::swap(lo[i], hi[i]);
            for (long long x = lo[0]; x <= hi[0]; ++x)
                for (long long y = lo[1]; y <= hi[1]; ++y)
                    for (long long z = lo[2]; z <= hi[2]; ++z) {
                        const auto it = grid.find({x, y, z});
                        if (it == grid.end()) continue;
                        for (int v : it->second) {
                            if (v == a || v == b) continue;
                            const auto& p = points[v];
                            const double s = OpenMesh::dot(p - pa, pb - pa) / (len * len);
                            if (s <= 0.0 || s >= 1.0) continue;
                            if ((pa + s * (pb - pa) - p).norm() <= opts.on_edge_tolerance * len) {
                                ++c.t_junctions;
                                problem("vertex " + std::to_string(v) + " lies on edge " +
                                        std::to_string(a) + "-" + std::to_string(b) +
                                        " (T-junction)");
                            }
                        }
                    }
        }
    }
    return c;
}

/// The corner triples and points of an OpenMesh mesh, read through its face-vertex circulator
/// only (the check does not rely on the mesh's own halfedge bookkeeping beyond that).
template <class Mesh>
void corner_triples(const Mesh& mesh, std::vector<OpenMesh::Vec3d>& points,
                    std::vector<std::array<int, 3>>& triangles) {
    points.clear();
    triangles.clear();
    for (auto v : mesh.vertices()) {
        const auto& p = mesh.point(v);
        points.emplace_back(double(p[0]), double(p[1]), double(p[2]));
    }
    for (auto f : mesh.faces()) {
        std::array<int, 3> t{-1, -1, -1};
        int k = 0;
        for (auto v : mesh.fv_range(f)) {
            if (k < 3) t[k] = v.idx();
            ++k;
        }
        triangles.push_back(t);
    }
}

template <class Mesh>
Conformity check_conformity(const Mesh& mesh, const ConformityOptions& opts = {}) {
    std::vector<OpenMesh::Vec3d> points;
    std::vector<std::array<int, 3>> triangles;
    corner_triples(mesh, points, triangles);
    return check_conformity(points, triangles, opts);
}

}  // namespace subdivkit::test
