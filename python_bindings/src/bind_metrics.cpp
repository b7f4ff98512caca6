// subdivkit._core: the geometric error of a mesh against a sphere, normal angular error and
// triangle quality (lib/subdivkit/metrics), each as a dict of plain numbers.

#include "bindings.h"

#include <string>
#include <vector>

#include "subdivkit/core/error.h"
#include "subdivkit/metrics/normal_error.h"
#include "subdivkit/metrics/quality.h"
#include "subdivkit/metrics/sphere_error.h"

namespace subdivkit::python {

namespace {

py::dict angle_dict(const metrics::AngleStats& s) {
    py::dict d;
    d["max"] = s.max;
    d["mean"] = s.mean;
    d["rms"] = s.rms;
    d["samples"] = s.samples;
    d["undefined"] = s.undefined;
    return d;
}

/// `normals` (an (n, 3) array) or, when None, the normals the mesh carries.
std::vector<core::Vec3> normals_for(const Mesh& mesh, const py::object& normals, const char* who) {
    if (!normals.is_none()) return as_vec3s(normals, mesh.mesh().n_vertices(), "normals");
    if (!mesh.has_normals())
        core::fail<core::InvalidInput>(who, ": the mesh has no normals; pass normals=");
    return mesh.normals();
}

py::dict sphere_error(const Mesh& mesh, const core::Sphere& sphere, int quadrature_splits,
                      int hausdorff_samples) {
    metrics::SphereError e;
    {
        py::gil_scoped_release release;
        e = metrics::sphere_error(mesh.mesh(), sphere,
                                  {.quadrature_splits = quadrature_splits,
                                   .hausdorff_samples = hausdorff_samples});
    }
    py::dict d;
    d["max_vertex_deviation"] = e.max_vertex_deviation;
    d["max_deviation"] = e.max_deviation;
    d["mean_deviation"] = e.surface.mean;
    d["rms_deviation"] = e.surface.rms;
    d["hausdorff"] = e.hausdorff.distance();
    d["hausdorff_mesh_to_sphere"] = e.hausdorff.mesh_to_sphere;
    d["hausdorff_sphere_to_mesh"] = e.hausdorff.sphere_to_mesh;
    d["area"] = e.area_volume.area;
    d["volume"] = e.area_volume.volume;
    d["area_error"] = e.area_volume.area_error;
    d["volume_error"] = e.area_volume.volume_error;
    return d;
}

py::dict triangle_quality(const Mesh& mesh) {
    metrics::Quality q;
    {
        py::gil_scoped_release release;
        q = metrics::triangle_quality(mesh.mesh());
    }
    py::dict d;
    d["min_angle_deg"] = q.min_angle;
    d["max_angle_deg"] = q.max_angle;
    d["max_aspect"] = q.max_aspect;
    d["mean_aspect"] = q.mean_aspect;
    d["max_edge_ratio"] = q.max_edge_ratio;
    d["mean_edge_ratio"] = q.mean_edge_ratio;
    d["degenerate"] = q.degenerate;
    py::dict valence;
    for (const auto& [v, count] : q.valence) valence[py::int_(v)] = count;
    d["valence"] = valence;
    return d;
}

}  // namespace

void bind_metrics(py::module_& m) {
    m.def("sphere_error", &sphere_error, py::arg("mesh"), py::arg("sphere") = core::Sphere{},
          py::arg("quadrature_splits") = 2, py::arg("hausdorff_samples") = 4096);
    m.def(
        "vertex_normal_error",
        [](const Mesh& mesh, const py::object& normals, const core::Sphere& sphere) {
            const auto n = normals_for(mesh, normals, "vertex_normal_error");
            metrics::AngleStats s;
            {
                py::gil_scoped_release release;
                s = metrics::vertex_normal_error(mesh.mesh(), n, sphere);
            }
            return angle_dict(s);
        },
        py::arg("mesh"), py::arg("normals") = py::none(), py::arg("sphere") = core::Sphere{});
    m.def(
        "interpolated_normal_error",
        [](const Mesh& mesh, const py::object& normals, const core::Sphere& sphere, int density) {
            const auto n = normals_for(mesh, normals, "interpolated_normal_error");
            metrics::AngleStats s;
            {
                py::gil_scoped_release release;
                s = metrics::interpolated_normal_error(mesh.mesh(), n, sphere, density);
            }
            return angle_dict(s);
        },
        py::arg("mesh"), py::arg("normals") = py::none(), py::arg("sphere") = core::Sphere{},
        py::arg("density") = 4);
    m.def("triangle_quality", &triangle_quality, py::arg("mesh"));
}

}  // namespace subdivkit::python
