// Text reports of a sweep: an aligned table for reading, CSV for plotting, JSON for tools.

#include "subdivkit/compare/report.h"

#include "subdivkit/core/atomic_file.h"
#include "subdivkit/core/error.h"

#include <fmt/core.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <numbers>
#include <system_error>
#include <unistd.h>

namespace subdivkit::compare {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

std::string valence_string(const std::map<int, std::size_t>& h) {
    std::string s;
    for (const auto& [valence, count] : h)
        s += fmt::format("{}{}:{}", s.empty() ? "" : " ", valence, count);
    return s;
}

/// Shortest round-trip decimal of a double; "inf"/"nan" spelled out for CSV.
std::string num(double x) {
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    return fmt::format("{}", x);
}

std::vector<NormalMethod> methods_of(std::span<const Row> rows) {
    std::vector<NormalMethod> m;
    if (!rows.empty())
        for (const auto& n : rows.front().normals) m.push_back(n.method);
    return m;
}

std::string to_csv(std::span<const Row> rows) {
    const auto methods = methods_of(rows);
    std::string out;
    const auto header = csv_columns(methods);
    for (std::size_t i = 0; i < header.size(); ++i) out += (i ? "," : "") + header[i];
    out += '\n';
    for (const Row& r : rows) {
        if (r.normals.size() != methods.size())
            core::fail<core::InvalidInput>(
                "format_rows: rows measured with different normal methods");
        out += csv_row(r);
        out += '\n';
    }
    return out;
}

}  // namespace

std::string csv_row(const Row& r) {
    const auto& e = r.error;
    const auto& q = r.quality;
    std::vector<std::string> c{r.scheme,
                               r.family,
                               r.base,
                               std::to_string(r.level),
                               std::to_string(r.vertices),
                               std::to_string(r.faces),
                               num(e.max_vertex_deviation),
                               num(e.max_deviation),
                               num(e.surface.mean),
                               num(e.surface.rms),
                               num(e.hausdorff.distance()),
                               num(e.hausdorff.sphere_to_mesh),
                               num(e.area_volume.area_error),
                               num(e.area_volume.volume_error),
                               num(q.min_angle),
                               num(q.max_angle),
                               num(q.max_aspect),
                               num(q.mean_aspect),
                               num(q.max_edge_ratio),
                               num(q.mean_edge_ratio),
                               valence_string(q.valence)};
    for (const auto& n : r.normals)
        for (double x : {n.vertex.max, n.vertex.mean, n.vertex.rms, n.interior.max, n.interior.mean,
                         n.interior.rms})
            c.push_back(num(x * kDeg));
    for (const auto& n : r.normals) c.push_back(num(n.ms));
    c.push_back(num(r.subdivide_ms));
    c.push_back(num(r.metrics_ms));
    std::string out;
    for (std::size_t i = 0; i < c.size(); ++i) out += (i ? "," : "") + c[i];
    return out;
}

namespace {

nlohmann::json angle_json(const metrics::AngleStats& s) {
    return {{"max_deg", s.max * kDeg},
            {"mean_deg", s.mean * kDeg},
            {"rms_deg", s.rms * kDeg},
            {"samples", s.samples},
            {"undefined", s.undefined}};
}

/// JSON has no infinity: an infinite aspect (degenerate triangle) is written as null.
nlohmann::json finite_or_null(double x) {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

std::string to_json(std::span<const Row> rows) {
    nlohmann::json out = {
        {"angles", "degrees"}, {"times", "milliseconds"}, {"rows", nlohmann::json::array()}};
    for (const Row& r : rows) {
        const auto& e = r.error;
        const auto& q = r.quality;
        nlohmann::json valence = nlohmann::json::object();
        for (const auto& [v, count] : q.valence) valence[std::to_string(v)] = count;
        nlohmann::json normals = nlohmann::json::object();
        for (const auto& n : r.normals)
            normals[std::string(to_string(n.method))] = {{"vertex", angle_json(n.vertex)},
                                                         {"interior", angle_json(n.interior)},
                                                         {"ms", n.ms}};
        out["rows"].push_back({
            {"scheme", r.scheme},
            {"family", r.family},
            {"base", r.base},
            {"level", r.level},
            {"vertices", r.vertices},
            {"faces", r.faces},
            {"deviation",
             {{"max_vertex", e.max_vertex_deviation},
              {"max", e.max_deviation},
              {"mean", e.surface.mean},
              {"rms", e.surface.rms}}},
            {"hausdorff",
             {{"distance", e.hausdorff.distance()},
              {"mesh_to_sphere", e.hausdorff.mesh_to_sphere},
              {"sphere_to_mesh", e.hausdorff.sphere_to_mesh}}},
            {"area", {{"value", e.area_volume.area}, {"relative_error", e.area_volume.area_error}}},
            {"volume",
             {{"value", e.area_volume.volume}, {"relative_error", e.area_volume.volume_error}}},
            {"quality",
             {{"min_angle_deg", q.min_angle},
              {"max_angle_deg", q.max_angle},
              {"max_aspect", finite_or_null(q.max_aspect)},
              {"mean_aspect", q.mean_aspect},
              {"max_edge_ratio", finite_or_null(q.max_edge_ratio)},
              {"mean_edge_ratio", q.mean_edge_ratio},
              {"degenerate", q.degenerate},
              {"valence", valence}}},
            {"normals", normals},
            {"time_ms", {{"subdivide", r.subdivide_ms}, {"metrics", r.metrics_ms}}},
        });
    }
    return out.dump(2) + "\n";
}

std::string to_table(std::span<const Row> rows) {
    const auto methods = methods_of(rows);
    std::string out = fmt::format(
        "{:<12} {:<11} {:>2} {:>7} {:>7} {:>9} {:>9} {:>9} {:>9} {:>8} {:>8} "
        "{:>6} {:>6} {:>6}",
        "scheme", "base", "L", "V", "F", "max dev", "rms dev", "Hausdorff", "vtx dev", "area %",
        "vol %", "min∠", "max∠", "aspect");
    for (NormalMethod m : methods) out += fmt::format(" {:>13}", fmt::format("{}°", to_string(m)));
    out += fmt::format(" {:>9}\n", "ms");
    for (const Row& r : rows) {
        const auto& e = r.error;
        const auto& q = r.quality;
        out += fmt::format(
            "{:<12} {:<11} {:>2} {:>7} {:>7} {:>9.3e} {:>9.3e} {:>9.3e} {:>9.2e} {:>8.3f} "
            "{:>8.3f} {:>6.2f} {:>6.2f} {:>6.3f}",
            r.scheme, r.base, r.level, r.vertices, r.faces, e.max_deviation, e.surface.rms,
            e.hausdorff.distance(), e.max_vertex_deviation, 100 * e.area_volume.area_error,
            100 * e.area_volume.volume_error, q.min_angle, q.max_angle, q.max_aspect);
        for (const auto& n : r.normals)
            out += fmt::format(" {:>13}", fmt::format("{:.3f}/{:.3f}", n.vertex.max * kDeg,
                                                      n.interior.max * kDeg));
        out += fmt::format(" {:>9.3f}\n", r.subdivide_ms);
    }
    return out;
}

}  // namespace

Format parse_format(std::string_view name) {
    if (name == "table") return Format::table;
    if (name == "csv") return Format::csv;
    if (name == "json") return Format::json;
    core::fail<core::InvalidInput>("unknown format '", name, "' (expected table, csv or json)");
}

std::vector<std::string> csv_columns(std::span<const NormalMethod> methods) {
    std::vector<std::string> h{"scheme",         "family",          "base",
                               "level",          "vertices",        "faces",
                               "max_vertex_dev", "max_dev",         "mean_dev",
                               "rms_dev",        "hausdorff",       "hausdorff_sphere_to_mesh",
                               "area_err",       "volume_err",      "min_angle_deg",
                               "max_angle_deg",  "max_aspect",      "mean_aspect",
                               "max_edge_ratio", "mean_edge_ratio", "valence"};
    for (NormalMethod m : methods)
        for (const char* s :
             {"max", "mean", "rms", "interior_max", "interior_mean", "interior_rms"})
            h.push_back(fmt::format("normal_{}_{}_deg", to_string(m), s));
    for (NormalMethod m : methods) h.push_back(fmt::format("t_normals_{}_ms", to_string(m)));
    h.push_back("t_subdivide_ms");
    h.push_back("t_metrics_ms");
    return h;
}

void write_text_file(const std::filesystem::path& path, std::string_view text) {
    core::write_file_atomically(path, text);
}

std::string format_rows(std::span<const Row> rows, Format format) {
    switch (format) {
        case Format::table: return to_table(rows);
        case Format::csv: return to_csv(rows);
        case Format::json: return to_json(rows);
    }
    return {};
}

}  // namespace subdivkit::compare
