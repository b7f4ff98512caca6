// subdivkit._core: sphere() and sphere_buffers(), the request of `subdivkit sphere` run by the
// library's sphere pipeline (lib/subdivkit/sphere/pipeline.h). Names are parsed here, once.

#include "bindings.h"

#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "subdivkit/core/error.h"
#include "subdivkit/normals/face_average.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/sphere/pipeline.h"

namespace subdivkit::python {

namespace {

sphere::Request to_request(const std::optional<std::string>& scheme, std::optional<int> level,
                           const std::optional<std::string>& base, double radius,
                           const std::string& normals, std::optional<double> max_error,
                           std::optional<double> max_normal_angle, std::optional<double> pixels) {
    sphere::Request r;
    if (scheme) r.scheme = subdiv::parse_scheme(*scheme);
    if (base) r.base = shapes::parse_base(*base);
    r.level = level;
    r.normals = sphere::parse_normals(normals);
    r.radius = radius;
    r.max_error = max_error;
    r.max_normal_angle = max_normal_angle;
    r.pixels = pixels;
    return r;
}

/// The generic path's mesh (double precision), with the request's normals: the arrays equal
/// the CLI's output before its float32 rounding.
Mesh sphere_mesh(const std::optional<std::string>& scheme, std::optional<int> level,
                 const std::optional<std::string>& base, double radius, const std::string& normals,
                 std::optional<double> max_error, std::optional<double> max_normal_angle,
                 std::optional<double> pixels) {
    auto request = to_request(scheme, level, base, radius, normals, max_error, max_normal_angle,
                              pixels);
    request.force_generic = true;  // a Mesh needs the connectivity
    const auto plan = sphere::plan(request);
    py::gil_scoped_release release;
    auto mesh = sphere::refined_mesh(plan);
    if (plan.normals != sphere::Normals::flat) {
        auto vn = sphere::vertex_normals(mesh, plan.normals, plan.sphere());
        return Mesh(std::move(mesh), std::move(vn));
    }
    // Flat shading needs one normal per corner: three unshared vertices per face, each with
    // its face's normal, in the order core::to_unwelded_buffers writes them for the CLI.
    const auto fn = normals::face_normals(mesh);
    core::TriMesh unwelded;
    std::vector<core::Vec3> corner_normals;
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

SphereBuffers sphere_buffers(const std::optional<std::string>& scheme, std::optional<int> level,
                             const std::optional<std::string>& base, double radius,
                             const std::string& normals, std::optional<double> max_error,
                             std::optional<double> max_normal_angle, std::optional<double> pixels,
                             int threads, bool force_generic) {
    auto request = to_request(scheme, level, base, radius, normals, max_error, max_normal_angle,
                              pixels);
    request.threads = threads;
    request.force_generic = force_generic;
    const auto plan = sphere::plan(request);
    py::gil_scoped_release release;
    return SphereBuffers{sphere::build(plan)};
}

/// A read-only (rows, 3) view of `data` owned by `owner`.
template <class T>
py::array rows_of_three(const std::vector<T>& data, py::handle owner) {
    const auto rows = static_cast<py::ssize_t>(data.size() / 3);
    py::array a(py::dtype::of<T>(), {rows, py::ssize_t{3}},
                {static_cast<py::ssize_t>(3 * sizeof(T)), static_cast<py::ssize_t>(sizeof(T))},
                data.empty() ? nullptr : data.data(), owner);
    a.attr("setflags")(py::arg("write") = false);
    return a;
}

}  // namespace

void bind_sphere(py::module_& m) {
    m.def("sphere", &sphere_mesh, py::arg("scheme") = py::none(), py::arg("level") = py::none(),
          py::arg("base") = py::none(), py::arg("radius") = 1.0, py::arg("normals") = "analytic",
          py::kw_only(), py::arg("max_error") = py::none(),
          py::arg("max_normal_angle") = py::none(), py::arg("pixels") = py::none());

    py::class_<SphereBuffers>(m, "SphereBuffers")
        .def_property_readonly("positions",
                               [](py::object self) {
                                   return rows_of_three(
                                       self.cast<const SphereBuffers&>().result.buffers.positions,
                                       self);
                               })
        .def_property_readonly("normals",
                               [](py::object self) -> py::object {
                                   const auto& b = self.cast<const SphereBuffers&>().result.buffers;
                                   if (b.normals.empty()) return py::none();
                                   return rows_of_three(b.normals, self);
                               })
        .def_property_readonly("indices",
                               [](py::object self) {
                                   return rows_of_three(
                                       self.cast<const SphereBuffers&>().result.buffers.indices,
                                       self);
                               })
        .def_property_readonly("path",
                               [](const SphereBuffers& s) {
                                   return std::string(sphere::to_string(s.result.plan.path));
                               })
        .def_property_readonly("scheme",
                               [](const SphereBuffers& s) {
                                   return std::string(subdiv::to_string(s.result.plan.scheme));
                               })
        .def_property_readonly("base",
                               [](const SphereBuffers& s) {
                                   return std::string(shapes::to_string(s.result.plan.base));
                               })
        .def_property_readonly("level", [](const SphereBuffers& s) { return s.result.plan.level; })
        .def_property_readonly("normals_method",
                               [](const SphereBuffers& s) {
                                   return std::string(sphere::to_string(s.result.plan.normals));
                               })
        .def_property_readonly("threads",
                               [](const SphereBuffers& s) { return s.result.plan.threads; })
        .def_property_readonly("timings",
                               [](const SphereBuffers& s) {
                                   py::dict d;
                                   d["base"] = s.result.ms.base;
                                   d["subdivide"] = s.result.ms.subdivide;
                                   d["normals"] = s.result.ms.normals;
                                   d["buffers"] = s.result.ms.buffers;
                                   return d;
                               })
        .def("__repr__", [](const SphereBuffers& s) {
            const auto& p = s.result.plan;
            return "<SphereBuffers " + std::string(subdiv::to_string(p.scheme)) + " " +
                   std::string(shapes::to_string(p.base)) + " level " + std::to_string(p.level) +
                   ", " + std::to_string(s.result.buffers.triangle_count()) + " triangles, " +
                   std::string(sphere::to_string(p.path)) + " path>";
        });

    m.def("sphere_buffers", &sphere_buffers, py::arg("scheme") = py::none(),
          py::arg("level") = py::none(), py::arg("base") = py::none(), py::arg("radius") = 1.0,
          py::arg("normals") = "analytic", py::kw_only(), py::arg("max_error") = py::none(),
          py::arg("max_normal_angle") = py::none(), py::arg("pixels") = py::none(),
          py::arg("threads") = 1, py::arg("force_generic") = false);
}

}  // namespace subdivkit::python
