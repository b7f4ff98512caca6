// numpy arrays in and out of the bindings: zero-copy read-only views of the mesh's own storage,
// and checked conversion of caller arrays (dtype and shape here, values in core::from_arrays).

#include "bindings.h"

#include <cmath>
#include <string>

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"

namespace subdivkit::python {

namespace {

std::string shape_string(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) {
        if (i) s += ", ";
        s += std::to_string(a.shape(i));
    }
    return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string dtype_string(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

/// `obj` as a numpy array without converting its dtype (lists become arrays).
py::array as_array(const py::object& obj, const char* what) {
    if (obj.is_none()) throw py::type_error(std::string(what) + " must be an array, not None");
    py::array a = py::array::ensure(obj);
    if (!a)
        throw py::type_error(std::string(what) + " must be array-like, got " +
                             py::str(py::type::of(obj).attr("__name__")).cast<std::string>());
    return a;
}

void require_n_by_3(const py::array& a, const char* what) {
    if (a.ndim() != 2 || a.shape(1) != 3)
        core::fail<core::InvalidInput>(what, " must have shape (n, 3), got ", shape_string(a));
}

}  // namespace

Mesh::Mesh(core::TriMesh mesh, std::vector<core::Vec3> normals)
    : mesh_(std::move(mesh)), normals_(std::move(normals)) {
    if (!normals_.empty() && normals_.size() != mesh_.n_vertices())
        core::fail<core::InvalidInput>("Mesh: ", normals_.size(), " normals for ",
                                       mesh_.n_vertices(), " vertices");
    faces_.reserve(3 * mesh_.n_faces());
    core::for_each_triangle(mesh_, "Mesh", [&](auto, const auto& corners) {
        for (auto v : corners) faces_.push_back(static_cast<std::int32_t>(v.idx()));
    });
}

py::array vec3_view(const core::Vec3* data, std::size_t n, py::handle owner) {
    const auto rows = static_cast<py::ssize_t>(n);
    py::array view(py::dtype::of<double>(), {rows, py::ssize_t{3}},
                   {py::ssize_t{sizeof(core::Vec3)}, py::ssize_t{sizeof(double)}},
                   n ? data[0].data() : nullptr, owner);
    view.attr("setflags")(py::arg("write") = false);
    return view;
}

py::array vec3_array(std::vector<core::Vec3>&& v) {
    auto* owned = new std::vector<core::Vec3>(std::move(v));
    py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<core::Vec3>*>(p); });
    const auto rows = static_cast<py::ssize_t>(owned->size());
    return py::array(py::dtype::of<double>(), {rows, py::ssize_t{3}},
                     {py::ssize_t{sizeof(core::Vec3)}, py::ssize_t{sizeof(double)}},
                     owned->empty() ? nullptr : owned->front().data(), owner);
}

py::array_t<double, py::array::c_style> as_points(const py::object& obj, const char* what) {
    const py::array a = as_array(obj, what);
    const char kind = a.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u')
        throw py::type_error(std::string(what) +
                             " must hold real numbers (float or integer), got dtype " +
                             dtype_string(a));
    require_n_by_3(a, what);
    return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
}

py::array_t<std::int64_t, py::array::c_style> as_triangles(const py::object& obj,
                                                           const char* what) {
    const py::array a = as_array(obj, what);
    const char kind = a.dtype().kind();
    if (kind != 'i' && kind != 'u')
        throw py::type_error(std::string(what) +
                             " must hold integers (vertex indices), got dtype " + dtype_string(a));
    require_n_by_3(a, what);
    if (kind == 'u' && a.itemsize() == 8) {
        // uint64 indices above INT64_MAX would wrap on conversion; find them first.
        const auto u = py::array_t<std::uint64_t, py::array::c_style>::ensure(a);
        const auto* p = u.data();
        for (py::ssize_t i = 0; i < u.size(); ++i)
            if (p[i] > static_cast<std::uint64_t>(INT64_MAX))
                core::fail<core::InvalidInput>(what, ": index ", p[i], " at row ", i / 3,
                                               " is out of range");
    }
    return py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
}

std::vector<core::Vec3> as_vec3s(const py::object& obj, std::size_t n, const char* what) {
    const auto a = as_points(obj, what);
    if (static_cast<std::size_t>(a.shape(0)) != n)
        core::fail<core::InvalidInput>(what, " has ", a.shape(0), " rows for ", n, " vertices");
    std::vector<core::Vec3> out(n);
    const double* p = a.data();
    for (std::size_t i = 0; i < n; ++i) {
        out[i] = core::Vec3(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
        if (!std::isfinite(out[i][0]) || !std::isfinite(out[i][1]) || !std::isfinite(out[i][2]))
            core::fail<core::InvalidInput>(what, ": row ", i, " is not finite");
    }
    return out;
}

}  // namespace subdivkit::python
