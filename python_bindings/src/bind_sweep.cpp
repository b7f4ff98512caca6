// subdivkit._core: sweeps (sweep/plan.h, sweep/journal.h): a plan's configurations, running
// one of them (GIL released), and the rows file every backend records into. The plans of
// stress, compare and bench are made in bind_stress.cpp and bind_compare.cpp.

#include "bindings.h"

#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "subdivkit/core/error.h"
#include "subdivkit/sweep/journal.h"
#include "subdivkit/sweep/plan.h"

namespace subdivkit::python {

void bind_sweep(py::module_& m) {
    py::class_<sweep::Plan>(m, "SweepPlan")
        .def_readonly("kind", &sweep::Plan::kind)
        .def_readonly("columns", &sweep::Plan::columns)
        .def_readonly("keys", &sweep::Plan::keys)
        .def_property_readonly("header", [](const sweep::Plan& p) { return sweep::header(p); })
        .def("__len__", [](const sweep::Plan& p) { return p.keys.size(); })
        .def(
            "run",
            [](const sweep::Plan& p, std::size_t i) {
                if (i >= p.keys.size())
                    core::fail<core::InvalidInput>(p.kind, " sweep: configuration ", i, " of ",
                                                   p.keys.size(), " does not exist");
                py::gil_scoped_release release;
                return p.run(i);
            },
            py::arg("index"))
        .def(
            "block",
            [](const sweep::Plan& p, std::size_t i, const std::vector<std::string>& rows,
               const std::string& worker,
               double ms) { return sweep::block(p, i, rows, worker, ms); },
            py::arg("index"), py::arg("rows"), py::arg("worker"), py::arg("ms"));

    py::class_<sweep::Journal>(m, "SweepJournal")
        .def(py::init([](const sweep::Plan& plan, const std::optional<std::filesystem::path>& path,
                         bool resume) {
                 return std::make_unique<sweep::Journal>(plan, path.value_or(""), resume);
             }),
             py::arg("plan"), py::arg("path"), py::arg("resume"))
        .def("__len__", &sweep::Journal::size)
        .def("done", &sweep::Journal::done, py::arg("index"))
        .def_property_readonly("n_done", &sweep::Journal::n_done)
        .def_property_readonly("resumed", &sweep::Journal::resumed)
        .def("record", &sweep::Journal::record, py::arg("index"), py::arg("block"))
        .def("text", &sweep::Journal::text)
        .def("finish", &sweep::Journal::finish);

    m.def("sweep_columns", [] {
        std::vector<std::string> out;
        for (auto c : sweep::sweep_columns()) out.emplace_back(c);
        return out;
    });
    m.def(
        "is_timing_column", [](const std::string& name) { return sweep::is_timing_column(name); },
        py::arg("name"));
    m.def("this_worker", &sweep::this_worker);
}

}  // namespace subdivkit::python
