// subdivkit bench's measurements: each row of a compare sweep, timed per stage.

#include "subdivkit/compare/bench.h"

#include "subdivkit/core/atomic_file.h"
#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf.h"
#include "subdivkit/metrics/normal_error.h"
#include "subdivkit/metrics/quality.h"
#include "subdivkit/metrics/sphere_error.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/scene/scene.h"

#include <fmt/core.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>

namespace subdivkit::compare {

namespace {

double stage_ms(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
        .count();
}

/// Removes the file when it goes out of scope.
struct TemporaryFile {
    std::filesystem::path path;
    ~TemporaryFile() {
        std::error_code ignored;
        std::filesystem::remove(path, ignored);
    }
};

}  // namespace

double bench_error(const BenchRow& c, std::string_view metric) {
    if (metric == "max_dev") return c.max_dev;
    if (metric == "rms_dev") return c.rms_dev;
    if (metric == "hausdorff") return c.hausdorff;
    if (metric == "normal") return c.normal_interior_deg;
    core::fail<core::InvalidInput>("unknown --metric '", metric,
                                   "' (expected max_dev, rms_dev, hausdorff or normal)");
}

void validate(const BenchOptions& opts) {
    if (opts.sweep.normals.empty())
        core::fail<core::InvalidInput>("bench needs at least one normal method");
    if (opts.sweep.repeats < 1)
        core::fail<core::InvalidInput>("--repeats ", opts.sweep.repeats, " must be at least 1");
    if (opts.render_size < 0 || opts.render_size > scene::max_image_side)
        core::fail<core::InvalidInput>("--render-size ", opts.render_size, " is not in 0..",
                                       scene::max_image_side);
    bench_error(BenchRow{}, opts.metric);
}

std::vector<BenchRow> run_bench(const BenchOptions& bench) {
    validate(bench);
    SweepOptions opts = bench.sweep;
    const int repeats = opts.repeats;
    scene::Scene sc;
    sc.image.width = sc.image.height = std::max(1, bench.render_size);
    // A name of its own (several benches may run at once), ending in .glb as write_gltf needs.
    TemporaryFile glb{
        core::temporary_sibling(std::filesystem::temp_directory_path() / "subdivkit-bench")};
    glb.path += ".glb";

    std::vector<BenchRow> configs;
    opts.on_row = [&](const Row& row, const core::TriMesh& mesh) {
        // Metrics again (repeats − 1 more times), for their median.
        std::vector<double> metric_ms{row.metrics_ms};
        std::vector<std::vector<OpenMesh::Vec3d>> all_normals;
        for (const auto& n : row.normals)
            all_normals.push_back(compute_normals(mesh, n.method, opts.sphere));
        for (int r = 1; r < repeats; ++r) {
            const auto t0 = std::chrono::steady_clock::now();
            for (const auto& normals : all_normals) {
                metrics::vertex_normal_error(mesh, normals, opts.sphere);
                metrics::interpolated_normal_error(mesh, normals, opts.sphere, opts.normal_density);
            }
            const auto e = metrics::sphere_error(mesh, opts.sphere, opts.error);
            const auto q = metrics::triangle_quality(mesh);
            const double ms = stage_ms(t0);
            if (!std::isfinite(e.max_deviation) || q.valence.empty())
                core::fail<core::InvalidInput>("bench: metrics failed on ", row.scheme, " level ",
                                               row.level);
            metric_ms.push_back(ms);
        }
        for (const auto& n : row.normals) {
            BenchRow c;
            c.scheme = row.scheme;
            c.family = row.family;
            c.base = row.base;
            c.normals = std::string(to_string(n.method));
            c.level = row.level;
            c.vertices = row.vertices;
            c.faces = row.faces;
            c.max_dev = row.error.max_deviation;
            c.rms_dev = row.error.surface.rms;
            c.hausdorff = row.error.hausdorff.distance();
            c.normal_max_deg = n.vertex.max * 180.0 / std::numbers::pi;
            c.normal_interior_deg = n.interior.max * 180.0 / std::numbers::pi;
            c.t_subdivide = row.subdivide_ms;
            c.t_normals = n.ms;
            c.t_metrics = median(metric_ms);
            const auto buffers = core::to_indexed_buffers(mesh,
                                                          all_normals[&n - row.normals.data()]);
            std::vector<double> export_ms, render_ms;
            for (int r = 0; r < repeats; ++r) {
                if (bench.export_gltf) {
                    const auto t0 = std::chrono::steady_clock::now();
                    io::write_gltf(glb.path, buffers);
                    export_ms.push_back(stage_ms(t0));
                }
                if (bench.render_size > 0) {
                    const auto t0 = std::chrono::steady_clock::now();
                    const auto image = raster::render(buffers, sc);
                    render_ms.push_back(stage_ms(t0));
                    if (image.rgb.empty()) core::fail<core::InvalidInput>("bench: empty render");
                }
            }
            c.t_export = median(export_ms);
            c.t_render = median(render_ms);
            configs.push_back(c);
        }
    };
    run_sweep(opts);
    return configs;
}

void mark_pareto(std::vector<BenchRow>& configs, std::string_view metric) {
    std::vector<std::size_t> order(configs.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        const double ta = configs[a].total(), tb = configs[b].total();
        return ta != tb ? ta < tb
                        : bench_error(configs[a], metric) < bench_error(configs[b], metric);
    });
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i : order) {
        const double e = bench_error(configs[i], metric);
        if (e < best) {
            configs[i].pareto = true;
            best = e;
        }
    }
}

std::vector<std::string> bench_csv_columns(bool with_pareto) {
    std::vector<std::string> c{"scheme",         "family",         "base",
                               "level",          "normals",        "vertices",
                               "faces",          "max_dev",        "rms_dev",
                               "hausdorff",      "normal_max_deg", "normal_interior_max_deg",
                               "t_subdivide_ms", "t_normals_ms",   "t_metrics_ms",
                               "t_export_ms",    "t_render_ms",    "t_total_ms",
                               "metric",         "error"};
    if (with_pareto) c.push_back("pareto");
    return c;
}

std::string bench_csv_row(const BenchRow& c, std::string_view metric, bool with_pareto) {
    std::string line = fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                                   c.scheme, c.family, c.base, c.level, c.normals, c.vertices,
                                   c.faces, c.max_dev, c.rms_dev, c.hausdorff, c.normal_max_deg,
                                   c.normal_interior_deg, c.t_subdivide, c.t_normals, c.t_metrics,
                                   c.t_export, c.t_render, c.total(), metric,
                                   bench_error(c, metric));
    if (with_pareto) line += c.pareto ? ",1" : ",0";
    return line;
}

std::vector<BenchRow> bench_rows_from_csv(std::string_view text) {
    auto split = [](std::string_view line) {
        std::vector<std::string_view> f;
        std::size_t start = 0;
        for (std::size_t comma; (comma = line.find(',', start)) != std::string_view::npos;
             start = comma + 1)
            f.push_back(line.substr(start, comma - start));
        f.push_back(line.substr(start));
        return f;
    };
    std::vector<BenchRow> rows;
    std::size_t pos = text.find('\n');
    if (pos == std::string_view::npos) return rows;
    const auto header = split(text.substr(0, pos));
    auto column = [&](std::string_view name, bool required) -> std::size_t {
        const auto it = std::find(header.begin(), header.end(), name);
        if (it == header.end() && required)
            core::fail<core::InvalidInput>("bench CSV: no column '", name, "'");
        return static_cast<std::size_t>(it - header.begin());
    };
    const std::size_t scheme = column("scheme", true), family = column("family", true),
                      base = column("base", true), level = column("level", true),
                      normals = column("normals", true), vertices = column("vertices", true),
                      faces = column("faces", true), pareto = column("pareto", false);
    const char* numbers[] = {"max_dev",
                             "rms_dev",
                             "hausdorff",
                             "normal_max_deg",
                             "normal_interior_max_deg",
                             "t_subdivide_ms",
                             "t_normals_ms",
                             "t_metrics_ms",
                             "t_export_ms",
                             "t_render_ms"};
    std::vector<std::size_t> at;
    for (const char* n : numbers) at.push_back(column(n, true));
    for (++pos; pos < text.size();) {
        std::size_t nl = text.find('\n', pos);
        if (nl == std::string_view::npos) nl = text.size();
        const auto f = split(text.substr(pos, nl - pos));
        pos = nl + 1;
        if (f.size() != header.size())
            core::fail<core::InvalidInput>("bench CSV: a row has ", f.size(), " fields, not ",
                                           header.size());
        auto number = [&](std::size_t i) {
            double x = 0;
            const auto v = f[i];
            if (std::from_chars(v.data(), v.data() + v.size(), x).ec != std::errc{})
                core::fail<core::InvalidInput>("bench CSV: '", v, "' in column ", header[i],
                                               " is not a number");
            return x;
        };
        BenchRow r;
        r.scheme = f[scheme];
        r.family = f[family];
        r.base = f[base];
        r.normals = f[normals];
        r.level = static_cast<int>(number(level));
        r.vertices = static_cast<std::size_t>(number(vertices));
        r.faces = static_cast<std::size_t>(number(faces));
        double* fields[] = {
            &r.max_dev,     &r.rms_dev,   &r.hausdorff, &r.normal_max_deg, &r.normal_interior_deg,
            &r.t_subdivide, &r.t_normals, &r.t_metrics, &r.t_export,       &r.t_render};
        for (std::size_t k = 0; k < at.size(); ++k) *fields[k] = number(at[k]);
        r.pareto = pareto < header.size() && f[pareto] == "1";
        rows.push_back(std::move(r));
    }
    return rows;
}

sweep::Plan bench_plan(const BenchOptions& opts) {
    validate(opts);
    if (opts.sweep.schemes.empty()) core::fail<core::InvalidInput>("bench sweep: no scheme given");
    if (opts.sweep.bases.empty()) core::fail<core::InvalidInput>("bench sweep: no base given");
    struct Pair {
        const SchemeInfo* scheme;
        shapes::Base base;
    };
    auto pairs = std::make_shared<std::vector<Pair>>();
    sweep::Plan plan;
    plan.kind = "bench";
    plan.columns = bench_csv_columns(false);
    for (const SchemeInfo* s : opts.sweep.schemes)
        for (const shapes::Base b : opts.sweep.bases) {
            pairs->push_back({s, b});
            plan.keys.push_back(std::string(s->name) + '/' + std::string(shapes::to_string(b)));
        }
    auto shared = std::make_shared<BenchOptions>(opts);
    shared->sweep.on_row = nullptr;
    plan.run = [pairs, shared](std::size_t i) {
        if (i >= pairs->size())
            core::fail<core::InvalidInput>("bench sweep: configuration ", i, " of ", pairs->size(),
                                           " does not exist");
        BenchOptions one = *shared;
        one.sweep.schemes = {(*pairs)[i].scheme};
        one.sweep.bases = {(*pairs)[i].base};
        std::vector<std::string> rows;
        for (const BenchRow& r : run_bench(one))
            rows.push_back(bench_csv_row(r, one.metric, false));
        return rows;
    };
    return plan;
}

}  // namespace subdivkit::compare
