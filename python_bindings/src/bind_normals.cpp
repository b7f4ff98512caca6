// subdivkit._core: face normals, face-averaged vertex normals, analytic sphere normals.

#include "bindings.h"

#include <string>
#include <vector>

#include "subdivkit/normals/analytic.h"
#include "subdivkit/normals/face_average.h"
#include "subdivkit/subdiv/projectors.h"

namespace subdivkit::python {

void bind_normals(py::module_& m) {
    m.def(
        "face_normals",
        [](const Mesh& mesh) {
            std::vector<core::Vec3> n;
            {
                py::gil_scoped_release release;
                n = normals::face_normals(mesh.mesh());
            }
            return vec3_array(std::move(n));
        },
        py::arg("mesh"));
    m.def(
        "vertex_normals",
        [](const Mesh& mesh, const std::string& method) {
            const auto weighting = normals::parse_weighting(method);
            std::vector<core::Vec3> n;
            {
                py::gil_scoped_release release;
                n = normals::vertex_normals(mesh.mesh(), weighting);
            }
            return vec3_array(std::move(n));
        },
        py::arg("mesh"), py::arg("method") = "angle");
    m.def(
        "analytic_normals",
        [](const Mesh& mesh, const core::Sphere& sphere) {
            const subdiv::SphereProjection surface(sphere);
            std::vector<core::Vec3> n;
            {
                py::gil_scoped_release release;
                n = normals::analytic_normals(mesh.mesh(), surface);
            }
            return vec3_array(std::move(n));
        },
        py::arg("mesh"), py::arg("sphere") = core::Sphere{});
}

}  // namespace subdivkit::python
