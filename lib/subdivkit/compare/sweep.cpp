// Sweeps of scheme × base × level: refine step by step, time each step, measure each level.

#include "subdivkit/compare/sweep.h"

#include "subdivkit/core/error.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/normals/face_average.h"
#include "subdivkit/subdiv/projectors.h"

#include <algorithm>
#include <chrono>

namespace subdivkit::compare {

namespace {

double elapsed_ms(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
        .count();
}

constexpr NormalMethod kMethods[] = {NormalMethod::uniform, NormalMethod::area, NormalMethod::angle,
                                     NormalMethod::max, NormalMethod::analytic};

}  // namespace

std::string_view to_string(NormalMethod m) {
    switch (m) {
        case NormalMethod::uniform: return "uniform";
        case NormalMethod::area: return "area";
        case NormalMethod::angle: return "angle";
        case NormalMethod::max: return "max";
        case NormalMethod::analytic: return "analytic";
    }
    return "?";
}

std::vector<NormalMethod> parse_normal_list(std::string_view list) {
    std::vector<NormalMethod> out;
    if (list == "none") return out;
    if (list == "all") return {std::begin(kMethods), std::end(kMethods)};
    std::size_t start = 0;
    while (start <= list.size()) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        const std::string_view item = list.substr(start, comma - start);
        start = comma + 1;
        if (item.empty()) continue;
        const auto* it = std::find_if(std::begin(kMethods), std::end(kMethods),
                                      [&](NormalMethod m) { return to_string(m) == item; });
        if (it == std::end(kMethods))
            core::fail<core::InvalidInput>("unknown normal method '", item,
                                           "' (expected uniform, area, angle, max, analytic, "
                                           "all or none)");
        if (std::find(out.begin(), out.end(), *it) != out.end())
            core::fail<core::InvalidInput>("normal method '", item, "' is listed twice");
        out.push_back(*it);
    }
    return out;
}

std::vector<OpenMesh::Vec3d> compute_normals(const core::TriMesh& mesh, NormalMethod method,
                                             const core::Sphere& sphere) {
    switch (method) {
        case NormalMethod::uniform:
            return normals::vertex_normals(mesh, normals::Weighting::uniform);
        case NormalMethod::area: return normals::vertex_normals(mesh, normals::Weighting::area);
        case NormalMethod::angle: return normals::vertex_normals(mesh, normals::Weighting::angle);
        case NormalMethod::max: return normals::vertex_normals(mesh, normals::Weighting::max);
        case NormalMethod::analytic:
            return normals::analytic_normals(mesh, subdiv::SphereProjection(sphere));
    }
    return {};
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    const std::size_t mid = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + mid, v.end());
    if (v.size() % 2 == 1) return v[mid];
    const double hi = v[mid];
    return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + mid));
}

std::vector<Row> run_sweep(const SweepOptions& opts) {
    if (opts.schemes.empty()) core::fail<core::InvalidInput>("run_sweep: no scheme given");
    if (opts.bases.empty()) core::fail<core::InvalidInput>("run_sweep: no base given");
    if (opts.min_level < 0 || opts.max_level < opts.min_level)
        core::fail<core::InvalidInput>("run_sweep: levels ", opts.min_level, "-", opts.max_level,
                                       " are not 0 <= min <= max");
    if (opts.repeats < 1)
        core::fail<core::InvalidInput>("run_sweep: repeats ", opts.repeats, " must be at least 1");
    const subdiv::SphereProjection check(opts.sphere);  // validates the sphere
    (void)check;

    std::vector<Row> rows;
    core::ProgressStage progress(opts.progress, "meshes",
                                 opts.schemes.size() * opts.bases.size() *
                                     static_cast<std::size_t>(opts.max_level - opts.min_level + 1));
    for (const SchemeInfo* scheme : opts.schemes) {
        for (const shapes::Base base : opts.bases) {
            // Timing runs of the whole chain (all but the last repeat), then the measured run.
            std::vector<std::vector<double>> times(opts.max_level + 1);
            for (int r = 0; r + 1 < opts.repeats; ++r) {
                auto mesh = refine(*scheme, base, 0, opts.sphere);
                double total = 0.0;
                for (int level = 1; level <= opts.max_level; ++level) {
                    const auto t0 = std::chrono::steady_clock::now();
                    scheme->step(mesh, opts.sphere);
                    total += elapsed_ms(t0);
                    times[level].push_back(total);
                }
            }
            auto mesh = refine(*scheme, base, 0, opts.sphere);
            double total = 0.0;
            for (int level = 0; level <= opts.max_level; ++level) {
                if (level > 0) {
                    const auto t0 = std::chrono::steady_clock::now();
                    scheme->step(mesh, opts.sphere);
                    total += elapsed_ms(t0);
                }
                times[level].push_back(total);
                if (level < opts.min_level) continue;

                Row row;
                row.scheme = std::string(scheme->name);
                row.family = std::string(scheme->family);
                row.base = std::string(shapes::to_string(base));
                row.level = level;
                row.vertices = mesh.n_vertices();
                row.faces = mesh.n_faces();
                row.subdivide_ms = median(times[level]);
                double metrics_ms = 0.0;
                for (NormalMethod method : opts.normals) {
                    std::vector<double> ms;
                    std::vector<OpenMesh::Vec3d> n;
                    for (int r = 0; r < opts.repeats; ++r) {
                        const auto t0 = std::chrono::steady_clock::now();
                        n = compute_normals(mesh, method, opts.sphere);
                        ms.push_back(elapsed_ms(t0));
                    }
                    const auto t0 = std::chrono::steady_clock::now();
                    NormalResult result{method, metrics::vertex_normal_error(mesh, n, opts.sphere),
                                        metrics::interpolated_normal_error(mesh, n, opts.sphere,
                                                                           opts.normal_density),
                                        median(ms)};
                    metrics_ms += elapsed_ms(t0);
                    row.normals.push_back(result);
                }
                const auto t0 = std::chrono::steady_clock::now();
                row.error = metrics::sphere_error(mesh, opts.sphere, opts.error);
                row.quality = metrics::triangle_quality(mesh);
                row.metrics_ms = metrics_ms + elapsed_ms(t0);
                if (opts.on_row) opts.on_row(row, mesh);
                rows.push_back(std::move(row));
                progress.advance();
            }
        }
    }
    return rows;
}

}  // namespace subdivkit::compare
