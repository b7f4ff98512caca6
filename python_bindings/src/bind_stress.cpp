// subdivkit._core: the numerical stress test behind `subdivkit stress`, and its invariant
// checks (CGAL's exact predicates) applied to any mesh.

#include "bindings.h"

#include <algorithm>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include <pybind11/stl.h>

#include "subdivkit/core/error.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/stress/checks.h"
#include "subdivkit/stress/stress.h"
#include "subdivkit/subdiv/split.h"

namespace subdivkit::python {

namespace {

/// A centre as the CLI names it ("origin", "far" = (1e6, 1e6, 1e6)) or three numbers.
core::Vec3 to_centre(const py::handle& c) {
    if (py::isinstance<py::str>(c)) {
        const auto name = c.cast<std::string>();
        if (name == "origin") return {0.0, 0.0, 0.0};
        if (name == "far") return {1e6, 1e6, 1e6};
        core::fail<core::InvalidInput>("stress: centre '", name,
                                       "' is not 'origin', 'far' or three numbers");
    }
    const auto xyz = c.cast<std::vector<double>>();
    if (xyz.size() != 3)
        core::fail<core::InvalidInput>("stress: a centre has ", xyz.size(), " coordinates, not 3");
    return {xyz[0], xyz[1], xyz[2]};
}

/// The options of stress() and stress_plan(), checked.
stress::StressOptions stress_options(
    const std::vector<std::string>& schemes, const std::vector<std::string>& bases,
    const std::vector<std::string>& precisions, const std::vector<double>& radii,
    const py::sequence& centres, int rotations, std::uint64_t seed, std::uint64_t max_faces,
    std::uint64_t max_memory, std::uint64_t self_intersection_faces, double tolerance) {
    stress::StressOptions o;
    o.schemes.clear();
    for (const auto& s : schemes) o.schemes.push_back(subdiv::parse_scheme(s));
    o.bases.clear();
    for (const auto& b : bases) o.bases.push_back(shapes::parse_base(b));
    o.precisions.clear();
    for (const auto& p : precisions) o.precisions.push_back(stress::parse_precision(p));
    o.radii = radii;
    o.centres.clear();
    for (const auto& c : centres) o.centres.push_back(to_centre(c));
    o.rotations = rotations;
    o.seed = seed;
    if (max_faces < 4)
        core::fail<core::InvalidInput>("stress: max_faces ", max_faces, " is below 4");
    o.max_faces = max_faces;
    o.max_memory = max_memory;
    o.self_intersection_faces = self_intersection_faces;
    o.radial_tolerance = tolerance;
    return o;
}

std::string run_stress(const std::vector<std::string>& schemes,
                       const std::vector<std::string>& bases,
                       const std::vector<std::string>& precisions, const std::vector<double>& radii,
                       const py::sequence& centres, int rotations, std::uint64_t seed,
                       std::uint64_t max_faces, std::uint64_t max_memory,
                       std::uint64_t self_intersection_faces, int threads, double tolerance,
                       const std::string& format) {
    auto o = stress_options(schemes, bases, precisions, radii, centres, rotations, seed, max_faces,
                            max_memory, self_intersection_faces, tolerance);
    if (threads < 0) core::fail<core::InvalidInput>("stress: threads ", threads, " is negative");
    o.threads = threads > 0 ? threads
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (format != "table" && format != "csv" && format != "json")
        core::fail<core::InvalidInput>("stress: format '", format, "' is not table, csv or json");
    py::gil_scoped_release release;
    const auto report = stress::run_stress(o);
    return format == "json"  ? stress::to_json(report)
           : format == "csv" ? stress::to_csv(report)
                             : stress::to_table(report, true);
}

py::dict check_mesh(const Mesh& mesh, const core::Sphere& sphere, bool self_intersections) {
    py::dict d;
    stress::Geometry g;
    stress::TopologyCheck t;
    stress::FaceClasses classes;
    double radial = 0, min_angle = 0;
    long long crossings = -1;
    std::uint64_t hash = 0;
    {
        py::gil_scoped_release release;
        g = stress::geometry_of(mesh.mesh());
        t = stress::check_topology(g);
        classes = stress::classify_faces(g, sphere.center);
        radial = stress::max_relative_radial_error(g.points, sphere);
        min_angle = stress::min_angle_degrees(g);
        hash = stress::mesh_hash(mesh.mesh());
        if (self_intersections) {
            if (!t.closed_manifold || classes.degenerate)
                core::fail<core::InvalidInput>(
                    "check_mesh: self-intersections need a closed manifold without degenerate "
                    "faces (",
                    t.problem.empty() ? "degenerate faces" : t.problem, ")");
            crossings = static_cast<long long>(stress::count_self_intersections(g));
        }
    }
    d["closed_manifold"] = t.closed_manifold;
    d["oriented"] = t.oriented;
    d["euler"] = t.euler;
    d["problem"] = t.problem;
    d["degenerate"] = classes.degenerate;
    d["inverted"] = classes.inverted;
    d["max_relative_radial_error"] = radial;
    d["min_angle_deg"] = min_angle;
    d["hash"] = hash;
    d["self_intersections"] = crossings < 0 ? py::object(py::none())
                                            : py::object(py::int_(crossings));
    return d;
}

}  // namespace

void bind_stress(py::module_& m) {
    m.def("stress", &run_stress, py::arg("schemes"), py::arg("bases"), py::arg("precisions"),
          py::arg("radii"), py::arg("centres"), py::arg("rotations"), py::arg("seed"),
          py::arg("max_faces"), py::arg("max_memory"), py::arg("self_intersection_faces"),
          py::arg("threads"), py::arg("tolerance"), py::arg("format"));
    m.def(
        "stress_plan",
        [](const std::vector<std::string>& schemes, const std::vector<std::string>& bases,
           const std::vector<std::string>& precisions, const std::vector<double>& radii,
           const py::sequence& centres, int rotations, std::uint64_t seed, std::uint64_t max_faces,
           std::uint64_t max_memory, std::uint64_t self_intersection_faces, double tolerance) {
            return stress::sweep_plan(stress_options(schemes, bases, precisions, radii, centres,
                                                     rotations, seed, max_faces, max_memory,
                                                     self_intersection_faces, tolerance));
        },
        py::arg("schemes"), py::arg("bases"), py::arg("precisions"), py::arg("radii"),
        py::arg("centres"), py::arg("rotations"), py::arg("seed"), py::arg("max_faces"),
        py::arg("max_memory"), py::arg("self_intersection_faces"), py::arg("tolerance"));
    m.def("check_mesh", &check_mesh, py::arg("mesh"), py::arg("sphere") = core::Sphere{},
          py::arg("self_intersections") = false);
}

}  // namespace subdivkit::python
