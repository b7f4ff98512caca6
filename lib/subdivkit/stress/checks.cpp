// Invariant checks over plain arrays. Based on: CGAL's exact predicates (Shewchuk-style filtered
// orientation and collinearity tests of Exact_predicates_inexact_constructions_kernel) and
// Polygon Mesh Processing's self_intersections (box intersection plus exact triangle tests).
//
// Topology is checked without any halfedge structure: the corners are bucketed by vertex
// (counting sort, linear time), each bucket holds the vertex's outgoing directed edges and the
// link edges opposite it, and a closed oriented 2-manifold is exactly a mesh where every
// directed edge is used once, its reverse is used once, and every vertex's link is one cycle.

#include "subdivkit/stress/checks.h"

#include "subdivkit/core/error.h"
#include "subdivkit/metrics/angle.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <utility>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

namespace subdivkit::stress {

using core::Vec3;

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;

Point to_point(const Vec3& p) { return {p[0], p[1], p[2]}; }

void require_indices(const Geometry& g, const char* who) {
    const auto n = static_cast<long long>(g.points.size());
    for (std::size_t f = 0; f < g.faces.size(); ++f)
        for (int i : g.faces[f])
            if (i < 0 || i >= n)
                core::fail<core::InvalidInput>(who, ": face ", f, " refers to vertex ", i, " of ",
                                               n);
}

}  // namespace

FaceClasses classify_faces(const Geometry& g, const Vec3& centre) {
    require_indices(g, "classify_faces");
    FaceClasses out;
    const Point c = to_point(centre);
    for (const auto& t : g.faces) {
        const Point a = to_point(g.points[static_cast<std::size_t>(t[0])]);
        const Point b = to_point(g.points[static_cast<std::size_t>(t[1])]);
        const Point d = to_point(g.points[static_cast<std::size_t>(t[2])]);
        if (CGAL::collinear(a, b, d)) {
            ++out.degenerate;
            continue;
        }
        // Counter-clockwise seen from outside: the centre lies on the negative side.
        if (CGAL::orientation(a, b, d, c) != CGAL::NEGATIVE) ++out.inverted;
    }
    return out;
}

TopologyCheck check_topology(const Geometry& g) {
    TopologyCheck out;
    const std::size_t nv = g.points.size();
    for (std::size_t f = 0; f < g.faces.size(); ++f) {
        const auto& t = g.faces[f];
        for (int i : t)
            if (i < 0 || static_cast<std::size_t>(i) >= nv) {
                out.problem = "face " + std::to_string(f) + " refers to vertex " +
                              std::to_string(i) + " of " + std::to_string(nv);
                return out;
            }
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
            out.problem = "face " + std::to_string(f) + " repeats a vertex";
            return out;
        }
    }
    // Bucket the corners by vertex: corner (a, b, c) at a gives the directed edge a→b and the
    // link edge b→c of a.
    std::vector<std::size_t> start(nv + 1, 0);
    for (const auto& t : g.faces)
        for (int i : t) ++start[static_cast<std::size_t>(i) + 1];
    for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    std::vector<std::pair<int, int>> link(3 * g.faces.size());
    {
        std::vector<std::size_t> fill(start.begin(), start.end() - 1);
        for (const auto& t : g.faces)
            for (int k = 0; k < 3; ++k)
                link[fill[static_cast<std::size_t>(t[k])]++] = {t[(k + 1) % 3], t[(k + 2) % 3]};
    }
    auto bucket = [&](std::size_t v) {
        return std::span<const std::pair<int, int>>(link.data() + start[v],
                                                    start[v + 1] - start[v]);
    };

    bool oriented = true, manifold = true;
    std::size_t directed = 0;
    std::string problem;
    auto note = [&](std::string p) {
        if (problem.empty()) problem = std::move(p);
    };
    for (std::size_t v = 0; v < nv; ++v) {
        const auto fan = bucket(v);
        if (fan.empty()) {
            manifold = false;
            note("vertex " + std::to_string(v) + " is in no face");
            continue;
        }
        for (std::size_t i = 0; i < fan.size(); ++i) {
            const int b = fan[i].first;
            ++directed;
            for (std::size_t j = i + 1; j < fan.size(); ++j)
                if (fan[j].first == b) {
                    oriented = false;
                    note("edge " + std::to_string(v) + "→" + std::to_string(b) +
                         " is used twice in one direction");
                }
            // The reverse b→v must exist, once.
            std::size_t reverse = 0;
            for (const auto& [to, unused] : bucket(static_cast<std::size_t>(b)))
                if (to == static_cast<int>(v)) ++reverse;
            if (reverse == 0) {
                manifold = false;
                note("edge " + std::to_string(v) + "→" + std::to_string(b) +
                     " has no opposite (a boundary or an inconsistent orientation)");
            }
        }
        // The link: each fan entry b→c; one cycle through all of them.
        std::size_t steps = 0;
        int at = fan[0].second;
        while (steps < fan.size()) {
            auto it = std::find_if(fan.begin(), fan.end(),
                                   [at](const auto& e) { return e.first == at; });
            if (it == fan.end()) break;
            at = it->second;
            ++steps;
            if (at == fan[0].second) break;
        }
        if (steps != fan.size() || at != fan[0].second) {
            manifold = false;
            note("vertex " + std::to_string(v) + " is non-manifold (its " +
                 std::to_string(fan.size()) + " faces do not form one closed fan)");
        }
    }
    out.oriented = oriented;
    out.closed_manifold = manifold && oriented;
    // With every directed edge paired, E = directed / 2; otherwise count distinct edges.
    std::size_t edges = 0;
    if (out.closed_manifold) {
        edges = directed / 2;
    } else {
        std::vector<std::uint64_t> keys;
        keys.reserve(directed);
        for (const auto& t : g.faces)
            for (int k = 0; k < 3; ++k) {
                const auto a = static_cast<std::uint64_t>(std::min(t[k], t[(k + 1) % 3]));
                const auto b = static_cast<std::uint64_t>(std::max(t[k], t[(k + 1) % 3]));
                keys.push_back(a << 32 | b);
            }
        std::sort(keys.begin(), keys.end());
        edges = static_cast<std::size_t>(std::unique(keys.begin(), keys.end()) - keys.begin());
    }
    out.euler = static_cast<long long>(nv) - static_cast<long long>(edges) +
                static_cast<long long>(g.faces.size());
    out.problem = std::move(problem);
    return out;
}

std::size_t count_self_intersections(const Geometry& g) {
    require_indices(g, "count_self_intersections");
    using SurfaceMesh = CGAL::Surface_mesh<Point>;
    using VI = SurfaceMesh::Vertex_index;
    SurfaceMesh sm;
    sm.reserve(static_cast<SurfaceMesh::size_type>(g.points.size()),
               static_cast<SurfaceMesh::size_type>(3 * g.faces.size() / 2),
               static_cast<SurfaceMesh::size_type>(g.faces.size()));
    for (const auto& p : g.points) sm.add_vertex(to_point(p));
    for (std::size_t f = 0; f < g.faces.size(); ++f) {
        const auto& t = g.faces[f];
        const auto fi = sm.add_face(VI(static_cast<SurfaceMesh::size_type>(t[0])),
                                    VI(static_cast<SurfaceMesh::size_type>(t[1])),
                                    VI(static_cast<SurfaceMesh::size_type>(t[2])));
        if (fi == SurfaceMesh::null_face())
            core::fail<core::TopologyError>("count_self_intersections: face ", f,
                                            " makes the mesh non-manifold");
    }
    std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> pairs;
    CGAL::Polygon_mesh_processing::self_intersections(sm, std::back_inserter(pairs));
    return pairs.size();
}

double max_relative_radial_error(std::span<const Vec3> points, const core::Sphere& sphere) {
    long double worst = 0;
    const long double r = sphere.radius;
    for (const auto& p : points) {
        long double s = 0;
        for (int k = 0; k < 3; ++k) {
            const long double d = static_cast<long double>(p[k]) -
                                  static_cast<long double>(sphere.center[k]);
            s += d * d;
        }
        worst = std::max(worst, std::fabs(std::sqrt(s) - r));
    }
    return static_cast<double>(worst / r);
}

double min_angle_degrees(const Geometry& g) {
    require_indices(g, "min_angle_degrees");
    double smallest = M_PI;
    for (const auto& t : g.faces) {
        const Vec3& a = g.points[static_cast<std::size_t>(t[0])];
        const Vec3& b = g.points[static_cast<std::size_t>(t[1])];
        const Vec3& c = g.points[static_cast<std::size_t>(t[2])];
        const double la = (c - b).sqrnorm(), lb = (a - c).sqrnorm(), lc = (b - a).sqrnorm();
        if (la == 0.0 || lb == 0.0 || lc == 0.0) return 0.0;
        // The smallest angle is opposite the shortest side.
        double angle = 0;
        if (la <= lb && la <= lc) angle = metrics::angle_between(b - a, c - a);
        else if (lb <= lc) angle = metrics::angle_between(a - b, c - b);
        else angle = metrics::angle_between(a - c, b - c);
        smallest = std::min(smallest, angle);
    }
    return smallest * 180.0 / M_PI;
}

}  // namespace subdivkit::stress
