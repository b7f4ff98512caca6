#pragma once
// Shared by the binding files: the Python-side mesh, array conversion, and the bind_<module>
// functions module.cpp calls.

#include "subdivkit/core/mesh.h"
#include "subdivkit/sphere/pipeline.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <vector>

namespace subdivkit::raster {
struct Image;
}
namespace subdivkit::scene {
struct Scene;
}

namespace subdivkit::python {

namespace py = pybind11;

static_assert(sizeof(core::Vec3) == 3 * sizeof(double), "Vec3d must be three packed doubles");

/// The mesh Python sees: a core::TriMesh that never changes after construction, with optional
/// per-vertex normals and its faces as index triples.
///
/// Immutability is the invariant this class keeps: the numpy views it hands out point into its
/// own storage and stay valid as long as the Python object lives (the views hold a reference to
/// it), and `normals` always has as many entries as there are vertices, or none.
class Mesh {
public:
    /// \throw core::InvalidInput unless `normals` is empty or holds one normal per vertex, and
    ///        core::TopologyError unless every face is a triangle.
    explicit Mesh(core::TriMesh mesh, std::vector<core::Vec3> normals = {});

    const core::TriMesh& mesh() const { return mesh_; }
    const std::vector<core::Vec3>& normals() const { return normals_; }
    bool has_normals() const { return !normals_.empty(); }
    /// Three vertex indices per face, in face order, counter-clockwise seen from the front.
    const std::vector<std::int32_t>& faces() const { return faces_; }

private:
    core::TriMesh mesh_;
    std::vector<core::Vec3> normals_;
    std::vector<std::int32_t> faces_;
};

/// What sphere_buffers() returns: the sphere pipeline's result (float32 positions and normals,
/// uint32 indices, what was chosen and how long each stage took), shown to Python as views.
struct SphereBuffers {
    sphere::Result result;
};

/// A read-only (n, 3) float64 view of `n` packed Vec3s owned by `owner`.
py::array vec3_view(const core::Vec3* data, std::size_t n, py::handle owner);

/// `v` as a writable (n, 3) float64 array that takes over its storage (no copy).
py::array vec3_array(std::vector<core::Vec3>&& v);

/// `array` as a C-contiguous (n, 3) float64 array: the same object when it already is one,
/// else one converted copy. Real (float or integer) dtypes only.
/// \throw py::type_error for another dtype, core::InvalidInput for another shape; both name
///        `what`.
py::array_t<double, py::array::c_style> as_points(const py::object& array, const char* what);

/// `array` as a C-contiguous (m, 3) int64 array (one copy unless it already is one).
/// Integer dtypes only; the index range is checked by core::from_arrays.
py::array_t<std::int64_t, py::array::c_style> as_triangles(const py::object& array,
                                                           const char* what);

/// `array` as n packed Vec3s (one copy), checked as by `as_points` and to have `n` rows.
std::vector<core::Vec3> as_vec3s(const py::object& array, std::size_t n, const char* what);

/// `image` as an (H, W, 3) uint8 array that takes over its pixels (no copy). In
/// bind_raster.cpp, so only with the raster module.
py::array image_array(raster::Image&& image);

/// The scene `render` and `adaptive_sphere` take: None (the defaults, or `base`), a dict (the
/// scene JSON as Python objects) or a path to a scene JSON file. In bind_raster.cpp.
scene::Scene make_scene(const py::object& scene, const scene::Scene& base);

void bind_core(py::module_& m);
void bind_shapes(py::module_& m);
void bind_subdiv(py::module_& m);
void bind_normals(py::module_& m);
void bind_sphere(py::module_& m);
void bind_io(py::module_& m);
void bind_metrics(py::module_& m);
void bind_sweep(py::module_& m);
void bind_compare(py::module_& m);
void bind_raster(py::module_& m);
void bind_stress(py::module_& m);
void bind_view(py::module_& m);

}  // namespace subdivkit::python
