// subdivkit._core: render() by the scene's method (the bundled software rasterizer, or the
// Whitted ray tracer for Part 2 scenes), and PNG in and out, with images as (H, W, 3) uint8
// arrays.

#include "bindings.h"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <pybind11/stl.h>

#include <pybind11/stl/filesystem.h>

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf.h"
#include "subdivkit/io/gltf_scene.h"
#include "subdivkit/radiosity/radiosity.h"
#include "subdivkit/raster/image.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/render/scene_export.h"
#include "subdivkit/render/scene_render.h"
#include "subdivkit/scene/scene.h"

namespace subdivkit::python {

py::array image_array(raster::Image&& image) {
    auto* owned = new raster::Image(std::move(image));
    py::capsule owner(owned, [](void* p) { delete static_cast<raster::Image*>(p); });
    const auto h = static_cast<py::ssize_t>(owned->height),
               w = static_cast<py::ssize_t>(owned->width);
    return py::array(py::dtype::of<std::uint8_t>(), {h, w, py::ssize_t{3}},
                     {3 * w, py::ssize_t{3}, py::ssize_t{1}}, owned->rgb.data(), owner);
}

namespace {

/// An (H, W, 3) uint8 array as an Image (one copy). \throw py::type_error / core::InvalidInput.
raster::Image to_image(const py::object& obj) {
    const py::array a = py::array::ensure(obj);
    if (!a) throw py::type_error("image must be an array");
    if (a.dtype().kind() != 'u' || a.itemsize() != 1)
        throw py::type_error("image must have dtype uint8, got " +
                             py::str(a.dtype()).cast<std::string>());
    if (a.ndim() != 3 || a.shape(2) != 3)
        core::fail<core::InvalidInput>("image must have shape (height, width, 3), got ndim ",
                                       a.ndim());
    const auto c = py::array_t<std::uint8_t, py::array::c_style>::ensure(a);
    raster::Image image(static_cast<int>(c.shape(1)), static_cast<int>(c.shape(0)));
    if (!image.rgb.empty()) std::memcpy(image.rgb.data(), c.data(), image.rgb.size());
    return image;
}

}  // namespace

/// The scene, as `subdivkit render` builds it: `base` (the format's defaults, or what a glTF
/// file defines: its lights, camera and material), with `scene` on top: None, a dict (the scene
/// JSON as Python objects) or a path to a scene JSON file. Everything is checked by
/// scene::parse_scene / read_scene, in C++.
scene::Scene make_scene(const py::object& scene, const scene::Scene& base) {
    if (scene.is_none()) return base;
    if (py::isinstance<py::dict>(scene)) {
        const auto json = py::module_::import("json").attr("dumps")(scene).cast<std::string>();
        return scene::parse_scene(json, base);
    }
    if (py::isinstance<py::str>(scene) ||
        py::isinstance(scene, py::module_::import("os").attr("PathLike")))
        return scene::read_scene(scene.cast<std::filesystem::path>(), base);
    throw py::type_error("render: scene must be None, a dict or a path to a scene JSON file, got " +
                         py::str(py::type::of(scene).attr("__name__")).cast<std::string>());
}

namespace {

/// The mesh and base scene `mesh_or_path` gives, as `subdivkit render` reads them: a Mesh, or a
/// glTF file's mesh with its lights, camera and material (a scene glTF: its objects, no mesh).
struct Input {
    core::MeshBuffers buffers;
    scene::Scene base;
    std::optional<std::filesystem::path> path;  // a glTF file's
    bool has_mesh = false;
};

Input read_input(const py::object& mesh_or_path, const char* who) {
    Input in;
    if (mesh_or_path.is_none()) return in;  // the scene's objects alone
    if (py::isinstance<Mesh>(mesh_or_path)) {
        const Mesh& mesh = mesh_or_path.cast<const Mesh&>();
        py::gil_scoped_release release;
        in.buffers = core::to_indexed_buffers(mesh.mesh(), mesh.normals());
        in.has_mesh = true;
        return in;
    }
    if (!py::isinstance<py::str>(mesh_or_path) &&
        !py::isinstance(mesh_or_path, py::module_::import("os").attr("PathLike")))
        throw py::type_error(
            std::string(who) +
            ": mesh_or_path must be None, a Mesh or a path to a glTF file, got " +
            py::str(py::type::of(mesh_or_path).attr("__name__")).cast<std::string>());
    const auto path = mesh_or_path.cast<std::filesystem::path>();
    py::gil_scoped_release release;
    in.path = path;
    in.base = io::read_gltf_scene(path);
    in.has_mesh = in.base.objects.empty();
    if (in.has_mesh) in.buffers = io::read_gltf(path);
    return in;
}

py::array render(const py::object& mesh_or_path, const py::object& scene, int threads) {
    if (threads < 0) core::fail<core::InvalidInput>("render: threads ", threads, " is negative");
    Input in = read_input(mesh_or_path, "render");
    scene::Scene s = make_scene(scene, in.base);
    if (in.path)
        if (const auto note = io::fit_gltf_camera_aspect(s, in.base.camera.aspect))
            if (PyErr_WarnEx(PyExc_UserWarning, (in.path->string() + ": " + *note).c_str(), 1) != 0)
                throw py::error_already_set();
    raster::Image image;
    {
        py::gil_scoped_release release;
        image = render::render_scene(s, in.has_mesh ? &in.buffers : nullptr, {.threads = threads});
    }
    return image_array(std::move(image));
}

/// B per patch as an (N, 3) float64 array, and the solve's figures.
py::tuple radiosity_solve(const py::object& scene, int threads, double memory_budget_mib) {
    if (threads < 0) core::fail<core::InvalidInput>("radiosity: threads ", threads, " is negative");
    if (!(memory_budget_mib > 0) || memory_budget_mib > 1e9)
        core::fail<core::InvalidInput>("radiosity: memory_budget_mib ", memory_budget_mib,
                                       " is outside (0, 1e9]");
    scene::Scene s = make_scene(scene, scene::Scene{});
    s.method = scene::Method::radiosity;
    radiosity::Solution solution;
    {
        py::gil_scoped_release release;
        solution = radiosity::solve_scene(
            s, nullptr,
            {.threads = threads,
             .memory_budget = static_cast<std::uint64_t>(memory_budget_mib * 1024.0 * 1024.0)});
    }
    const std::size_t n = solution.radiosity.size();
    py::array_t<double> b({n, std::size_t{3}}), d({n, std::size_t{3}}),
        area(static_cast<py::ssize_t>(n));
    py::array_t<std::int32_t> object(static_cast<py::ssize_t>(n));
    auto bb = b.mutable_unchecked<2>();
    auto dd = d.mutable_unchecked<2>();
    auto aa = area.mutable_unchecked<1>();
    auto oo = object.mutable_unchecked<1>();
    for (std::size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) {
            bb(i, c) = solution.radiosity[i][c];
            dd(i, c) = solution.direct[i][c];
        }
        aa(i) = solution.patches[i].area;
        oo(i) = static_cast<std::int32_t>(solution.patches[i].object);
    }
    const auto& st = solution.stats;
    py::list residuals;
    for (const auto& it : st.history) residuals.append(it.residual);
    py::dict info;
    info["direct"] = d;
    info["area"] = area;
    info["object"] = object;
    info["iterations"] = st.iterations;
    info["residual"] = st.residual;
    info["residuals"] = residuals;
    info["rays"] = st.form_factors.rays;
    info["form_factors"] = st.nonzeros;
    info["raw_reciprocity_error"] = st.form_factors.raw_reciprocity_error;
    info["closure_error"] = st.form_factors.closure_error;
    info["energy_error"] = st.energy.relative_error();
    info["solve_ms"] = st.total_ms();
    return py::make_tuple(b, info);
}

std::vector<std::string> export_gltf(const std::filesystem::path& out,
                                     const py::object& mesh_or_path, const py::object& scene,
                                     bool embed) {
    Input in = read_input(mesh_or_path, "export_gltf");
    const scene::Scene s = make_scene(scene, in.base);
    py::gil_scoped_release release;
    return render::export_gltf(out, s, in.has_mesh ? &in.buffers : nullptr, embed);
}

}  // namespace

void bind_raster(py::module_& m) {
    m.def("radiosity", &radiosity_solve, py::arg("scene"), py::arg("threads") = 0,
          py::arg("memory_budget_mib") = 1024.0);
    m.def("render", &render, py::arg("mesh_or_path") = py::none(), py::arg("scene") = py::none(),
          py::arg("threads") = 0);
    m.def("export_gltf", &export_gltf, py::arg("path"), py::arg("mesh_or_path") = py::none(),
          py::arg("scene") = py::none(), py::arg("embed_buffers") = false);
    m.def(
        "write_png",
        [](const std::filesystem::path& path, const py::object& image) {
            const raster::Image img = to_image(image);
            py::gil_scoped_release release;
            raster::write_png(path, img);
        },
        py::arg("path"), py::arg("image"));
    m.def(
        "read_png",
        [](const std::filesystem::path& path) {
            raster::Image img;
            {
                py::gil_scoped_release release;
                img = raster::read_png(path);
            }
            return image_array(std::move(img));
        },
        py::arg("path"));
}

}  // namespace subdivkit::python
