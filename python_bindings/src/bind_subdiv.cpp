// subdivkit._core: subdivide() with a sphere, no projection, or a Python callable as projector.

#include "bindings.h"

#include <string>
#include <variant>

#include "subdivkit/core/error.h"
#include "subdivkit/subdiv/projectors.h"
#include "subdivkit/subdiv/split.h"
#include "subdivkit/subdiv/subdivide.h"

namespace subdivkit::python {

namespace {

/// A Python callable as a projector: called as fn(p) with p a (3,) float64 array, it returns
/// three numbers. It runs while subdivide() has released the GIL, so it takes the GIL for each
/// call. The callable is borrowed: the caller's reference keeps it alive for the whole call.
/// A Python exception it raises propagates unchanged (subdivide restores the mesh first).
class PythonProjector {
public:
    explicit PythonProjector(py::handle fn) : fn_(fn) {}

    core::Vec3 operator()(const core::Vec3& p) const {
        py::gil_scoped_acquire gil;
        py::array_t<double> arg(3);
        auto* a = arg.mutable_data();
        a[0] = p[0], a[1] = p[1], a[2] = p[2];
        const py::object r = fn_(arg);
        const py::array q = py::array::ensure(r);
        const char kind = q ? q.dtype().kind() : '?';
        if (!q || q.size() != 3 || (kind != 'f' && kind != 'i' && kind != 'u'))
            core::fail<core::InvalidInput>("subdivide: the projector returned ",
                                           std::string(py::repr(r)), " for point (", p,
                                           "); expected three numbers");
        const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(q);
        return {d.data()[0], d.data()[1], d.data()[2]};
    }

private:
    py::handle fn_;
};

using AnyProjector = std::variant<subdiv::NoProjection, subdiv::SphereProjection, PythonProjector>;

/// `projector` as a C++ projector: None or "none", "sphere" (the unit sphere), a Sphere, or a
/// callable. \throw py::type_error / core::InvalidInput for anything else.
AnyProjector to_projector(const py::object& projector) {
    if (projector.is_none()) return subdiv::NoProjection{};
    if (py::isinstance<py::str>(projector)) {
        const auto name = projector.cast<std::string>();
        if (name == "none") return subdiv::NoProjection{};
        if (name == "sphere") return subdiv::SphereProjection{};
        core::fail<core::InvalidInput>("subdivide: unknown projector '", name,
                                       "' (expected 'sphere', 'none', a Sphere or a callable)");
    }
    if (py::isinstance<core::Sphere>(projector))
        return subdiv::SphereProjection(projector.cast<core::Sphere>());
    if (PyCallable_Check(projector.ptr())) return PythonProjector(projector);
    throw py::type_error(
        "subdivide: projector must be 'sphere', 'none', None, a Sphere or a "
        "callable, got " +
        std::string(py::str(py::type::of(projector).attr("__name__"))));
}

Mesh subdivide(const Mesh& mesh, const std::string& scheme_name, int levels,
               const py::object& projector) {
    const auto scheme = subdiv::parse_scheme(scheme_name);
    const AnyProjector project = to_projector(projector);
    py::gil_scoped_release release;
    core::TriMesh out = mesh.mesh();
    std::visit([&](const auto& p) { subdiv::subdivide(out, scheme, levels, p); }, project);
    return Mesh(std::move(out));
}

}  // namespace

void bind_subdiv(py::module_& m) {
    m.def("subdivide", &subdivide, py::arg("mesh"), py::arg("scheme"), py::arg("levels"),
          py::arg("projector") = py::none());
    m.def(
        "refined_counts",
        [](const std::string& scheme, std::uint64_t vertices, std::uint64_t edges,
           std::uint64_t faces, int levels) {
            if (levels < 0)
                core::fail<core::InvalidInput>("refined_counts: level count ", levels,
                                               " is negative");
            const auto c = subdiv::refined_counts(subdiv::parse_scheme(scheme),
                                                  {vertices, edges, faces}, levels);
            return py::make_tuple(c.vertices, c.edges, c.faces);
        },
        py::arg("scheme"), py::arg("vertices"), py::arg("edges"), py::arg("faces"),
        py::arg("levels"));
}

}  // namespace subdivkit::python
