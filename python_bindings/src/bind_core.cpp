// subdivkit._core: the error mapping, Sphere, and Mesh (numpy arrays in and out).

#include "bindings.h"

#include <array>
#include <exception>
#include <span>
#include <sstream>
#include <string>

#include <pybind11/stl.h>

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/core/topology.h"
#include "subdivkit/subdiv/projectors.h"

namespace subdivkit::python {

namespace {

void register_errors(py::module_& m) {
    // A subclass of ValueError, so `except ValueError` catches it too. Lives as long as the
    // interpreter, like every extension's exception types.
    static PyObject* topology_error = PyErr_NewExceptionWithDoc(
        "subdivkit.TopologyError",
        "The mesh is not the topology an operation needs (a non-triangle face, a non-manifold "
        "vertex or edge, inconsistent orientation). A subclass of ValueError.",
        PyExc_ValueError, nullptr);
    if (!topology_error) throw py::error_already_set();
    m.attr("TopologyError") = py::handle(topology_error);

    // One translator, most derived type first: TopologyError derives from InvalidInput.
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const core::TopologyError& e) {
            PyErr_SetString(topology_error, e.what());
        } catch (const core::InvalidInput& e) {
            PyErr_SetString(PyExc_ValueError, e.what());
        } catch (const core::IOError& e) {
            PyErr_SetString(PyExc_OSError, e.what());
        }
    });
}

Mesh mesh_from_arrays(const py::object& vertices, const py::object& faces,
                      const py::object& normals) {
    const auto v = as_points(vertices, "vertices");
    const auto f = as_triangles(faces, "faces");
    std::vector<core::Vec3> n;
    if (!normals.is_none()) n = as_vec3s(normals, static_cast<std::size_t>(v.shape(0)), "normals");
    const std::span<const double> xyz(v.data(), static_cast<std::size_t>(v.size()));
    const std::span<const std::int64_t> tri(f.data(), static_cast<std::size_t>(f.size()));
    py::gil_scoped_release release;
    return Mesh(core::from_arrays<core::TriMesh>(xyz, tri), std::move(n));
}

std::string mesh_repr(const Mesh& self) {
    std::ostringstream os;
    os << "<subdivkit.Mesh: " << self.mesh().n_vertices() << " vertices, " << self.mesh().n_faces()
       << " faces" << (self.has_normals() ? ", with normals" : "") << ">";
    return os.str();
}

}  // namespace

void bind_core(py::module_& m) {
    register_errors(m);

    py::class_<core::Sphere>(m, "Sphere", "A sphere: centre and radius (> 0).")
        .def(py::init([](const std::array<double, 3>& center, double radius) {
                 const core::Sphere s{core::Vec3(center[0], center[1], center[2]), radius};
                 subdiv::SphereProjection check(s);  // throws InvalidInput for a bad sphere
                 return s;
             }),
             py::arg("center") = std::array<double, 3>{0.0, 0.0, 0.0}, py::arg("radius") = 1.0)
        .def_property_readonly("center",
                               [](const core::Sphere& s) {
                                   return py::make_tuple(s.center[0], s.center[1], s.center[2]);
                               })
        .def_property_readonly("radius", [](const core::Sphere& s) { return s.radius; })
        .def("__repr__", [](const core::Sphere& s) {
            std::ostringstream os;
            os.precision(17);
            os << "Sphere(center=(" << s.center[0] << ", " << s.center[1] << ", " << s.center[2]
               << "), radius=" << s.radius << ")";
            return os.str();
        });

    py::class_<Mesh>(m, "Mesh",
                     "An immutable triangle mesh (double precision) with optional per-vertex "
                     "normals.")
        .def_static("from_arrays", &mesh_from_arrays, py::arg("vertices"), py::arg("faces"),
                    py::arg("normals") = py::none())
        .def_property_readonly("positions",
                               [](py::object self) {
                                   const auto& mesh = self.cast<const Mesh&>().mesh();
                                   return vec3_view(mesh.points(), mesh.n_vertices(), self);
                               })
        .def_property_readonly("normals",
                               [](py::object self) -> py::object {
                                   const auto& mesh = self.cast<const Mesh&>();
                                   if (!mesh.has_normals()) return py::none();
                                   return vec3_view(mesh.normals().data(), mesh.normals().size(),
                                                    self);
                               })
        .def_property_readonly(
            "faces",
            [](py::object self) {
                const auto& faces = self.cast<const Mesh&>().faces();
                const auto rows = static_cast<py::ssize_t>(faces.size() / 3);
                constexpr auto item = static_cast<py::ssize_t>(sizeof(std::int32_t));
                py::array view(py::dtype::of<std::int32_t>(), {rows, py::ssize_t{3}},
                               {3 * item, item}, faces.data(), self);
                view.attr("setflags")(py::arg("write") = false);
                return view;
            })
        .def_property_readonly("n_vertices", [](const Mesh& s) { return s.mesh().n_vertices(); })
        .def_property_readonly("n_faces", [](const Mesh& s) { return s.mesh().n_faces(); })
        .def_property_readonly("n_edges", [](const Mesh& s) { return s.mesh().n_edges(); })
        .def(
            "with_normals",
            [](const Mesh& self, const py::object& normals) {
                auto n = as_vec3s(normals, self.mesh().n_vertices(), "normals");
                return Mesh(self.mesh(), std::move(n));
            },
            py::arg("normals"))
        .def("without_normals", [](const Mesh& self) { return Mesh(self.mesh()); })
        .def("euler_characteristic",
             [](const Mesh& self) { return core::euler_characteristic(self.mesh()); })
        .def("is_closed_manifold",
             [](const Mesh& self) { return core::is_closed_manifold(self.mesh()); })
        .def("signed_volume", [](const Mesh& self) { return core::signed_volume(self.mesh()); })
        .def("__repr__", &mesh_repr);
}

}  // namespace subdivkit::python
