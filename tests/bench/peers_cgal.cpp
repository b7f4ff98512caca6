// The CGAL contestant of the peer comparison (CGAL is kept to this one file: it is slow to compile):
// Surface_mesh refined by Subdivision_method_3::PTQ with a mask that places each edge point at
// the normalised midpoint and keeps the old vertices, i.e. our midpoint 1→4 on the sphere.

#include "peers.h"
#include "peers_check.h"

#include "subdivkit/shapes/solids.h"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <cmath>
#include <memory>

namespace subdivkit::bench::peers {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

/// PTQMask_3: edge points at the normalised midpoint, vertices unchanged.
struct NormalisedMidpointMask {
    Mesh* mesh;
    void edge_node(Mesh::Halfedge_index h, Point& pt) const {
        const Point& a = mesh->point(mesh->source(h));
        const Point& b = mesh->point(mesh->target(h));
        const double x = 0.5 * (a.x() + b.x()), y = 0.5 * (a.y() + b.y()),
                     z = 0.5 * (a.z() + b.z());
        const double s = 1.0 / std::sqrt(x * x + y * y + z * z);
        pt = Point(x * s, y * s, z * s);
    }
    void vertex_node(Mesh::Vertex_index v, Point& pt) const { pt = mesh->point(v); }
    void border_node(Mesh::Halfedge_index h, Point& ept, Point& vpt) const {
        edge_node(h, ept);
        vpt = mesh->point(mesh->target(h));
    }
};

}  // namespace

Contestant cgal_ptq_contestant() {
    auto mesh = std::make_shared<std::unique_ptr<Mesh>>();
    Contestant c;
    c.key = "cgal-ptq";
    c.name = "CGAL Surface_mesh PTQ, normalised-midpoint mask";
    c.scheme = "1to4";
    c.run = [mesh](int level) {
        const auto& d = shapes::tetrahedron_data();
        *mesh = std::make_unique<Mesh>();
        Mesh& m = **mesh;
        std::vector<Mesh::Vertex_index> v;
        for (const auto& p : d.vertices) v.push_back(m.add_vertex(Point(p[0], p[1], p[2])));
        for (const auto& t : d.triangles) m.add_face(v[t[0]], v[t[1]], v[t[2]]);
        CGAL::Subdivision_method_3::PTQ(m, NormalisedMidpointMask{&m},
                                        CGAL::parameters::number_of_iterations(level));
    };
    c.check = [mesh](int level) {
        Mesh& m = **mesh;
        if (m.has_garbage()) m.collect_garbage();
        std::vector<std::uint32_t> tris;
        tris.reserve(3 * m.number_of_faces());
        for (auto f : m.faces())
            for (auto v : CGAL::vertices_around_face(m.halfedge(f), m))
                tris.push_back(static_cast<std::uint32_t>(v.idx()));
        const auto point = [&m](std::uint64_t i) {
            const Point& p = m.point(Mesh::Vertex_index(static_cast<std::uint32_t>(i)));
            return std::array<double, 3>{p.x(), p.y(), p.z()};
        };
        return check_indexed(m.number_of_vertices(), tris, point, expected_faces(level, 4));
    };
    c.release = [mesh] { mesh->reset(); };
    return c;
}

}  // namespace subdivkit::bench::peers
