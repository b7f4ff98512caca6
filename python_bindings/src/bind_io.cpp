// subdivkit._core: glTF 2.0 / GLB writing and reading (io::write_gltf, io::read_gltf_mesh).

#include "bindings.h"

#include <array>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "subdivkit/convert/subdivide_model.h"
#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf.h"
#include "subdivkit/scene/scene.h"

namespace subdivkit::python {

namespace {

template <class V>
py::tuple vec3_tuple(const V& v) {
    return py::make_tuple(v[0], v[1], v[2]);
}

scene::Color to_color(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

void write_gltf(const std::filesystem::path& path, const Mesh& mesh,
                const std::optional<scene::Material>& material, bool embed_buffers) {
    py::gil_scoped_release release;
    const auto buffers = core::to_indexed_buffers(mesh.mesh(), mesh.normals());
    io::write_gltf(path, buffers, {.material = material, .embed_buffers = embed_buffers});
}

/// The sphere pipeline's buffers as they are: the same bytes `subdivkit sphere` writes.
void write_sphere_gltf(const std::filesystem::path& path, const SphereBuffers& sphere,
                       const std::optional<scene::Material>& material, bool embed_buffers) {
    py::gil_scoped_release release;
    io::write_gltf(path, sphere.result.buffers,
                   {.material = material, .embed_buffers = embed_buffers});
}

io::GltfReadOptions read_options(bool strict, std::optional<std::size_t> scene) {
    io::GltfReadOptions o;
    o.strict = strict;
    o.scene = scene;
    return o;
}

/// The reader's warnings as Python UserWarnings (an error when the warnings filter says so).
void emit_warnings(const std::filesystem::path& path,
                   const std::vector<io::GltfWarning>& warnings) {
    for (const auto& w : warnings) {
        const std::string text = path.string() + ": " + w.message;
        if (PyErr_WarnEx(PyExc_UserWarning, text.c_str(), 1) != 0) throw py::error_already_set();
    }
}

/// `subdivkit subdivide INPUT -o OUTPUT …` (convert::subdivide_model, the same request and
/// checks, the same bytes); the reader's warnings become UserWarnings; returns the summary.
py::dict subdivide_model(const std::filesystem::path& input, const std::filesystem::path& output,
                         const std::string& scheme, int levels, const std::string& project,
                         const std::string& normals, bool strict,
                         std::optional<std::size_t> scene) {
    convert::SubdivideRequest req;
    req.input = input;
    req.output = output;
    req.scheme = scheme;
    req.levels = levels;
    req.project = project;
    req.normals = normals;
    req.read = read_options(strict, scene);
    convert::SubdivideReport r;
    {
        py::gil_scoped_release release;
        r = convert::subdivide_model(req);
    }
    emit_warnings(input, r.warnings);
    py::dict d;
    d["file_vertices"] = r.file_vertices;
    d["file_triangles"] = r.file_triangles;
    d["welded_vertices"] = r.welded_vertices;
    d["merged"] = r.merged;
    d["vertices"] = r.out_vertices;
    d["triangles"] = r.out_triangles;
    d["boundary_edges"] = r.boundary_edges;
    d["closed"] = r.boundary_edges == 0;
    d["per_corner"] = r.attributes;
    d["ms"] = py::dict(py::arg("read") = r.read_ms, py::arg("subdivide") = r.subdivide_ms,
                       py::arg("normals") = r.normals_ms, py::arg("write") = r.write_ms);
    return d;
}

/// The file's triangles as a Mesh: positions and normals widened from float32 to double,
/// welded as the file indexes them; the reader's warnings become Python UserWarnings.
/// \throw core::IOError as io::read_gltf_mesh does, and core::TopologyError when the
/// triangles do not form a manifold OpenMesh can hold.
Mesh read_gltf(const std::filesystem::path& path, bool strict, std::optional<std::size_t> scene) {
    io::GltfMesh read;
    {
        py::gil_scoped_release release;
        read = io::read_gltf_mesh(path, read_options(strict, scene));
    }
    emit_warnings(path, read.warnings);
    py::gil_scoped_release release;
    const auto& buffers = read.buffers;
    auto mesh = core::from_arrays<core::TriMesh>(std::span<const float>(buffers.positions),
                                                 std::span<const std::uint32_t>(buffers.indices));
    std::vector<core::Vec3> normals;
    normals.reserve(buffers.normals.size() / 3);
    for (std::size_t i = 0; i + 2 < buffers.normals.size(); i += 3)
        normals.emplace_back(buffers.normals[i], buffers.normals[i + 1], buffers.normals[i + 2]);
    return Mesh(std::move(mesh), std::move(normals));
}

py::dict gltf_info(const std::filesystem::path& path, bool strict,
                   std::optional<std::size_t> scene) {
    io::GltfSummary s;
    {
        py::gil_scoped_release release;
        s = io::summarize_gltf(path, read_options(strict, scene));
    }
    py::dict d;
    d["generator"] = s.generator;
    d["version"] = s.version;
    d["meshes"] = s.meshes;
    d["primitives"] = s.primitives;
    d["nodes"] = s.nodes;
    d["materials"] = s.materials;
    d["lights"] = s.lights;
    d["cameras"] = s.cameras;
    d["vertices"] = s.vertices;
    d["triangles"] = s.triangles;
    d["has_normals"] = s.has_normals;
    d["has_phong_material"] = s.has_phong_material;
    d["index_type"] = s.index_type;
    d["min"] = vec3_tuple(s.min);
    d["max"] = vec3_tuple(s.max);
    d["file_bytes"] = s.file_bytes;
    d["scenes"] = s.scenes;
    d["extensions_used"] = s.extensions_used;
    d["extensions_required"] = s.extensions_required;
    py::list warnings;
    for (const auto& w : s.warnings) {
        py::dict wd;
        wd["code"] = w.code;
        wd["message"] = w.message;
        warnings.append(wd);
    }
    d["warnings"] = warnings;
    py::list prims;
    for (const auto& r : s.drawn) {
        py::dict pd;
        pd["node"] = r.node ? py::object(py::int_(*r.node)) : py::object(py::none());
        pd["mesh"] = r.mesh;
        pd["primitive"] = r.primitive;
        pd["mode"] = r.mode;
        pd["read"] = r.read;
        pd["triangles"] = r.triangles;
        pd["attributes"] = r.attributes;
        pd["ignored"] = r.ignored;
        prims.append(pd);
    }
    d["primitives"] = prims;
    return d;
}

}  // namespace

void bind_io(py::module_& m) {
    using Colour = std::array<double, 3>;
    const scene::Material defaults;
    py::class_<scene::Material>(m, "Material", "The lecture's Phong material.")
        .def(py::init([](const Colour& ka, const Colour& kd, const Colour& ks, double shininess,
                         const Colour& ke) {
                 return scene::Material{to_color(ka), to_color(kd), to_color(ks), shininess,
                                        to_color(ke)};
             }),
             py::arg("ka") = Colour{defaults.ka[0], defaults.ka[1], defaults.ka[2]},
             py::arg("kd") = Colour{defaults.kd[0], defaults.kd[1], defaults.kd[2]},
             py::arg("ks") = Colour{defaults.ks[0], defaults.ks[1], defaults.ks[2]},
             py::arg("shininess") = defaults.shininess,
             py::arg("ke") = Colour{defaults.ke[0], defaults.ke[1], defaults.ke[2]})
        .def_property_readonly("ka", [](const scene::Material& p) { return vec3_tuple(p.ka); })
        .def_property_readonly("kd", [](const scene::Material& p) { return vec3_tuple(p.kd); })
        .def_property_readonly("ks", [](const scene::Material& p) { return vec3_tuple(p.ks); })
        .def_property_readonly("shininess", [](const scene::Material& p) { return p.shininess; })
        .def_property_readonly("ke", [](const scene::Material& p) { return vec3_tuple(p.ke); });

    m.def("write_gltf", &write_gltf, py::arg("path"), py::arg("mesh"),
          py::arg("material") = scene::Material{}, py::arg("embed_buffers") = false);
    m.def("write_gltf", &write_sphere_gltf, py::arg("path"), py::arg("mesh"),
          py::arg("material") = scene::Material{}, py::arg("embed_buffers") = false);
    m.def("read_gltf", &read_gltf, py::arg("path"), py::kw_only(), py::arg("strict") = false,
          py::arg("scene") = std::nullopt);
    m.def(
        "read_gltf_material",
        [](const std::filesystem::path& path) {
            py::gil_scoped_release release;
            return io::read_gltf_mesh(path).material;
        },
        py::arg("path"));
    m.def("subdivide_model", &subdivide_model, py::arg("input"), py::arg("output"), py::kw_only(),
          py::arg("scheme") = "midpoint", py::arg("levels") = 1, py::arg("project") = "none",
          py::arg("normals") = "angle", py::arg("strict") = false, py::arg("scene") = std::nullopt);
    m.def("gltf_info", &gltf_info, py::arg("path"), py::kw_only(), py::arg("strict") = false,
          py::arg("scene") = std::nullopt);
}

}  // namespace subdivkit::python
