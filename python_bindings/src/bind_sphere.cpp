// subdivkit._core: sphere(), the pipeline of `subdivkit sphere` (base solid scaled to the
// radius, subdivided with projection onto the sphere, vertex normals), as a Mesh.

#include "bindings.h"

#include <cmath>
#include <string>
#include <vector>

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/normals/face_average.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"

namespace subdivkit::python {

namespace {

/// The same steps, in the same order, as apps/subdivkit/sphere_command.cpp, so that the
/// arrays equal the CLI's output (before its float32 rounding) for the same arguments.
Mesh sphere(const std::string& scheme_name, int level, const std::string& base_name,
            double radius, const std::string& normals_name) {
    const auto scheme = subdiv::parse_scheme(scheme_name);
    const auto base = shapes::parse_base(base_name);
    if (level < 0) core::fail<core::InvalidInput>("sphere: level ", level, " is negative");
    if (!(radius > 0.0) || !std::isfinite(radius))
        core::fail<core::InvalidInput>("sphere: radius ", radius, " is not a positive number");
    const bool none = normals_name == "none";
    const bool flat = normals_name == "flat";
    const bool analytic = normals_name == "analytic";
    const auto weighting = none || flat || analytic ? normals::Weighting::uniform
                                                    : normals::parse_weighting(normals_name);

    py::gil_scoped_release release;
    const subdiv::SphereProjection sphere(core::Sphere{{0, 0, 0}, radius});
    auto mesh = shapes::make_solid(base);
    for (auto v : mesh.vertices()) mesh.set_point(v, mesh.point(v) * radius);
    subdiv::subdivide(mesh, scheme, level, sphere);

    if (none) return Mesh(std::move(mesh));
    if (flat) {
        // Flat shading needs one normal per corner: three unshared vertices per face, each
        // with its face's normal, exactly as the CLI's --normals flat writes them.
        const auto fn = normals::face_normals(mesh);
        core::TriMesh unwelded;
        std::vector<Vec3> corner_normals;
        unwelded.reserve(3 * mesh.n_faces(), 3 * mesh.n_faces(), mesh.n_faces());
        corner_normals.reserve(3 * mesh.n_faces());
        for (auto f : mesh.faces()) {
            core::TriMesh::VertexHandle corner[3];
            int k = 0;
            for (auto v : mesh.fv_range(f)) {
                corner[k++] = unwelded.add_vertex(mesh.point(v));
                corner_normals.push_back(fn[static_cast<std::size_t>(f.idx())]);
            }
            unwelded.add_face(corner[0], corner[1], corner[2]);
        }
        return Mesh(std::move(unwelded), std::move(corner_normals));
    }
    auto vn = analytic ? normals::analytic_normals(mesh, sphere)
                       : normals::vertex_normals(mesh, weighting);
    return Mesh(std::move(mesh), std::move(vn));
}

}  // namespace

void bind_sphere(py::module_& m) {
    m.def("sphere", &sphere, py::arg("scheme") = "midpoint", py::arg("level") = 5,
          py::arg("base") = "tetrahedron", py::arg("radius") = 1.0,
          py::arg("normals") = "analytic");
}

}  // namespace subdivkit::python
