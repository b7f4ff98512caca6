// subdivkit._core: the scheme registry (ours and the OpenMesh, CGAL and OpenSubdiv reference
// schemes), refine(), the scheme x level sweep behind `subdivkit compare`, and contact sheets.

#include "bindings.h"

#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "subdivkit/compare/bench.h"
#include "subdivkit/compare/report.h"
#include "subdivkit/compare/schemes.h"
#include "subdivkit/compare/sheet.h"
#include "subdivkit/compare/sweep.h"
#include "subdivkit/compare/sweep_plan.h"
#include "subdivkit/core/error.h"
#include "subdivkit/raster/image.h"
#include "subdivkit/shapes/solids.h"

namespace subdivkit::python {

namespace {

/// A comma-separated list as the CLI takes it: a str as given, or a sequence of names joined.
std::string name_list(const py::object& names, const char* what) {
    if (py::isinstance<py::str>(names)) return names.cast<std::string>();
    if (!py::isinstance<py::sequence>(names))
        throw py::type_error(std::string(what) + " must be a str or a sequence of str");
    std::string out;
    for (const auto& item : names) {
        if (!py::isinstance<py::str>(item))
            throw py::type_error(std::string(what) + " must hold names (str), got " +
                                 py::str(py::type::of(item).attr("__name__")).cast<std::string>());
        if (!out.empty()) out += ',';
        out += item.cast<std::string>();
    }
    return out;
}

/// Levels as the CLI takes them ("N" or "A-B"), from an int, an (A, B) pair or such a str.
compare::LevelRange level_range(const py::object& levels) {
    if (py::isinstance<py::str>(levels))
        return compare::parse_level_range(levels.cast<std::string>());
    if (py::isinstance<py::int_>(levels) && !py::isinstance<py::bool_>(levels)) {
        const auto n = levels.cast<long long>();
        if (n < 0) core::fail<core::InvalidInput>("compare: level ", n, " is negative");
        return compare::parse_level_range(std::to_string(n));
    }
    if (py::isinstance<py::sequence>(levels) && py::len(levels) == 2) {
        const auto seq = levels.cast<py::sequence>();
        const auto a = seq[0].cast<long long>(), b = seq[1].cast<long long>();
        if (a < 0 || b < 0)
            core::fail<core::InvalidInput>("compare: levels (", a, ", ", b, ") are negative");
        std::string text = std::to_string(a);
        text += '-';
        text += std::to_string(b);
        return compare::parse_level_range(text);
    }
    throw py::type_error("compare: levels must be an int, a (min, max) pair or a str 'A-B'");
}

/// The options of compare() and compare_plan(), as the CLI parses them.
compare::SweepOptions compare_options(const py::object& schemes, const py::object& bases,
                                      const py::object& levels, const py::object& normals,
                                      int repeats, int quadrature_splits, int hausdorff_samples,
                                      int normal_density) {
    compare::SweepOptions opts;
    opts.schemes = compare::parse_scheme_list(name_list(schemes, "schemes"));
    opts.bases = compare::parse_base_list(name_list(bases, "bases"));
    const auto range = level_range(levels);
    opts.min_level = range.min;
    opts.max_level = range.max;
    opts.normals = compare::parse_normal_list(name_list(normals, "normals"));
    opts.repeats = repeats;
    opts.error = {.quadrature_splits = quadrature_splits, .hausdorff_samples = hausdorff_samples};
    opts.normal_density = normal_density;
    return opts;
}

std::string run_compare(const py::object& schemes, const py::object& bases,
                        const py::object& levels, const py::object& normals, int repeats,
                        int quadrature_splits, int hausdorff_samples, int normal_density,
                        const std::string& format) {
    const auto opts = compare_options(schemes, bases, levels, normals, repeats, quadrature_splits,
                                      hausdorff_samples, normal_density);
    const auto fmt = compare::parse_format(format);
    py::gil_scoped_release release;
    const auto rows = compare::run_sweep(opts);
    return compare::format_rows(rows, fmt);
}

py::list scheme_list() {
    py::list out;
    for (const auto& s : compare::schemes()) {
        py::dict d;
        d["name"] = std::string(s.name);
        d["family"] = std::string(s.family);
        d["description"] = std::string(s.description);
        d["face_factor"] = s.face_factor;
        d["interpolating"] = s.interpolating;
        out.append(d);
    }
    return out;
}

}  // namespace

void bind_compare(py::module_& m) {
    m.def("schemes", &scheme_list);
    m.def(
        "refine",
        [](const std::string& scheme, const std::string& base, int levels,
           const core::Sphere& sphere) {
            const auto& info = compare::find_scheme(scheme);
            const auto b = shapes::parse_base(base);
            if (levels < 0)
                core::fail<core::InvalidInput>("refine: level count ", levels, " is negative");
            py::gil_scoped_release release;
            return Mesh(compare::refine(info, b, levels, sphere));
        },
        py::arg("scheme"), py::arg("base") = "tetrahedron", py::arg("levels") = 1,
        py::arg("sphere") = core::Sphere{});
    m.def("compare", &run_compare, py::arg("schemes") = "ours", py::arg("bases") = "tetrahedron",
          py::arg("levels") = "0-5", py::arg("normals") = "all", py::arg("repeats") = 1,
          py::arg("quadrature_splits") = 2, py::arg("hausdorff_samples") = 4096,
          py::arg("normal_density") = 4, py::arg("format") = "csv");
    m.def(
        "compare_plan",
        [](const py::object& schemes, const py::object& bases, const py::object& levels,
           const py::object& normals, int repeats, int quadrature_splits, int hausdorff_samples,
           int normal_density) {
            return compare::sweep_plan(compare_options(schemes, bases, levels, normals, repeats,
                                                       quadrature_splits, hausdorff_samples,
                                                       normal_density));
        },
        py::arg("schemes") = "ours", py::arg("bases") = "tetrahedron", py::arg("levels") = "0-5",
        py::arg("normals") = "all", py::arg("repeats") = 1, py::arg("quadrature_splits") = 2,
        py::arg("hausdorff_samples") = 4096, py::arg("normal_density") = 4);
    m.def(
        "bench_plan",
        [](const py::object& schemes, const py::object& bases, const py::object& levels,
           const py::object& normals, int repeats, const std::string& metric, int render_size,
           bool export_gltf) {
            compare::BenchOptions bench;
            bench.sweep = compare_options(schemes, bases, levels, normals, repeats, 2, 4096, 4);
            bench.metric = metric;
            bench.render_size = render_size;
            bench.export_gltf = export_gltf;
            return compare::bench_plan(bench);
        },
        py::arg("schemes") = "all", py::arg("bases") = "tetrahedron", py::arg("levels") = "0-5",
        py::arg("normals") = "all", py::arg("repeats") = 5, py::arg("metric") = "max_dev",
        py::arg("render_size") = 256, py::arg("export") = true);
    m.def(
        "contact_sheet",
        [](const std::vector<const Mesh*>& meshes, int columns, int cell) {
            std::vector<const core::TriMesh*> ptrs;
            for (const Mesh* mesh : meshes) {
                if (!mesh) core::fail<core::InvalidInput>("contact_sheet: a mesh is None");
                ptrs.push_back(&mesh->mesh());
            }
            raster::Image image;
            {
                py::gil_scoped_release release;
                image = compare::contact_sheet(ptrs, columns, cell);
            }
            return image_array(std::move(image));
        },
        py::arg("meshes"), py::arg("columns") = 4, py::arg("cell") = 160);
}

}  // namespace subdivkit::python
