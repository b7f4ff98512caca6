// Loop and √3 subdivision by CGAL's Subdivision_method_3 on a Surface_mesh, one iteration per
// step, followed by projecting every vertex onto the sphere. The only file that includes CGAL.

#include "subdivkit/compare/schemes.h"

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/subdiv/projectors.h"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/subdivision_method_3.h>

#include <vector>

namespace subdivkit::compare::detail {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;

SurfaceMesh to_surface_mesh(const core::TriMesh& mesh) {
    SurfaceMesh sm;
    using Size = SurfaceMesh::size_type;
    sm.reserve(static_cast<Size>(mesh.n_vertices()), static_cast<Size>(mesh.n_edges()),
               static_cast<Size>(mesh.n_faces()));
    std::vector<SurfaceMesh::Vertex_index> vi;
    vi.reserve(mesh.n_vertices());
    for (auto v : mesh.vertices()) {
        const auto& p = mesh.point(v);
        vi.push_back(sm.add_vertex(Kernel::Point_3(p[0], p[1], p[2])));
    }
    for (const auto& c : core::corner_indices_of(mesh, "cgal"))
        if (sm.add_face(vi[c[0]], vi[c[1]], vi[c[2]]) == SurfaceMesh::null_face())
            core::fail<core::TopologyError>("CGAL: the mesh cannot be a Surface_mesh");
    return sm;
}

void from_surface_mesh(const SurfaceMesh& sm, const core::Sphere& sphere, core::TriMesh& out) {
    out.clear();
    out.reserve(sm.number_of_vertices(), sm.number_of_edges(), sm.number_of_faces());
    const subdiv::SphereProjection project(sphere);
    std::vector<int> index(sm.num_vertices(), -1);  // Surface_mesh index -> ours (compacted)
    for (auto v : sm.vertices()) {
        const auto& p = sm.point(v);
        index[v.idx()] = out.add_vertex(project(OpenMesh::Vec3d(p.x(), p.y(), p.z()))).idx();
    }
    for (auto f : sm.faces()) {
        core::TriMesh::VertexHandle vh[3];
        int k = 0;
        for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
            if (k == 3) core::fail<core::TopologyError>("CGAL: refined face is not a triangle");
            vh[k++] = core::TriMesh::VertexHandle(index[v.idx()]);
        }
        if (k != 3 || !out.add_face(vh[0], vh[1], vh[2]).is_valid())
            core::fail<core::TopologyError>("CGAL: refined face ", f.idx(), " could not be added");
    }
}

}  // namespace

void cgal_loop_step(core::TriMesh& mesh, const core::Sphere& sphere) {
    SurfaceMesh sm = to_surface_mesh(mesh);
    CGAL::Subdivision_method_3::Loop_subdivision(sm, CGAL::parameters::number_of_iterations(1));
    from_surface_mesh(sm, sphere, mesh);
}

void cgal_sqrt3_step(core::TriMesh& mesh, const core::Sphere& sphere) {
    SurfaceMesh sm = to_surface_mesh(mesh);
    CGAL::Subdivision_method_3::Sqrt3_subdivision(sm, CGAL::parameters::number_of_iterations(1));
    from_surface_mesh(sm, sphere, mesh);
}

}  // namespace subdivkit::compare::detail
