// subdivkit bench: run time against error. Sweeps scheme × base × level × normal method with
// repeats, times every stage of making and delivering a sphere (subdivide, normals, metrics,
// export, render; median of the repeats), writes CSV and a Pareto plot, and names the fastest
// configuration that meets a target error.

#include "commands.h"
#include "interrupt.h"
#include "compare_support.h"

#include "subdivkit/compare/report.h"
#include "subdivkit/compare/schemes.h"
#include "subdivkit/compare/sweep.h"
#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf.h"
#include "subdivkit/metrics/normal_error.h"
#include "subdivkit/metrics/quality.h"
#include "subdivkit/metrics/sphere_error.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/scene/scene.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

namespace subdivkit::cli {

namespace {

struct BenchArgs {
    std::string schemes = "all";
    std::string bases = "tetrahedron";
    std::string levels = "0-5";
    std::string normals = "all";
    int repeats = 5;
    std::string metric = "max_dev";
    double target = 1e-2;
    std::string output = "bench.csv";
    std::string plot;
    int render_size = 256;  // 0: no render stage
    bool no_export = false;
};

/// One configuration: scheme × base × level × normal method.
struct Config {
    std::string scheme, family, base, normals;
    int level = 0;
    std::size_t vertices = 0, faces = 0;
    double max_dev = 0, rms_dev = 0, hausdorff = 0, normal_max_deg = 0, normal_interior_deg = 0;
    double t_subdivide = 0, t_normals = 0, t_metrics = 0, t_export = 0, t_render = 0;
    bool pareto = false;

    /// Making and delivering the sphere: everything but measuring it.
    double total() const { return t_subdivide + t_normals + t_export + t_render; }
};

double elapsed_ms(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

double error_of(const Config& c, const std::string& metric) {
    if (metric == "max_dev") return c.max_dev;
    if (metric == "rms_dev") return c.rms_dev;
    if (metric == "hausdorff") return c.hausdorff;
    if (metric == "normal") return c.normal_interior_deg;
    core::fail<core::InvalidInput>("unknown --metric '", metric,
                                   "' (expected max_dev, rms_dev, hausdorff or normal)");
}

/// Marks the configurations no other one beats in both total time and error.
void mark_pareto(std::vector<Config>& configs, const std::string& metric) {
    std::vector<std::size_t> order(configs.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        const double ta = configs[a].total(), tb = configs[b].total();
        return ta != tb ? ta < tb : error_of(configs[a], metric) < error_of(configs[b], metric);
    });
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i : order) {
        const double e = error_of(configs[i], metric);
        if (e < best) {
            configs[i].pareto = true;
            best = e;
        }
    }
}

/// `metric` names the error the `error` and `pareto` columns are about.
std::string to_csv(const std::vector<Config>& configs, const std::string& metric) {
    std::string out =
        "scheme,family,base,level,normals,vertices,faces,max_dev,rms_dev,hausdorff,"
        "normal_max_deg,normal_interior_max_deg,t_subdivide_ms,t_normals_ms,t_metrics_ms,"
        "t_export_ms,t_render_ms,t_total_ms,metric,error,pareto\n";
    for (const Config& c : configs)
        out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", c.scheme,
                           c.family, c.base, c.level, c.normals, c.vertices, c.faces, c.max_dev,
                           c.rms_dev, c.hausdorff, c.normal_max_deg, c.normal_interior_deg,
                           c.t_subdivide, c.t_normals, c.t_metrics, c.t_export, c.t_render,
                           c.total(), metric, error_of(c, metric), c.pareto ? 1 : 0);
    return out;
}

void run_bench(const BenchArgs& args) {
    compare::SweepOptions opts;
    opts.schemes = compare::parse_scheme_list(args.schemes);
    opts.bases = compare::parse_base_list(args.bases);
    const auto levels = compare::parse_level_range(args.levels);
    opts.min_level = levels.min;
    opts.max_level = levels.max;
    opts.normals = compare::parse_normal_list(args.normals);
    if (opts.normals.empty()) core::fail<core::InvalidInput>("bench needs at least one normal method");
    if (args.repeats < 1) core::fail<core::InvalidInput>("--repeats ", args.repeats, " must be at least 1");
    opts.repeats = args.repeats;
    if (args.render_size < 0 || args.render_size > scene::max_image_side)
        core::fail<core::InvalidInput>("--render-size ", args.render_size, " is not in 0..",
                                       scene::max_image_side);
    if (!(args.target > 0.0)) core::fail<core::InvalidInput>("--target ", args.target, " is not positive");
    error_of(Config{}, args.metric);  // validates --metric before the sweep
    require_sweep_memory(opts);

    scene::Scene sc;
    sc.image.width = sc.image.height = std::max(1, args.render_size);
    const auto glb = std::filesystem::temp_directory_path() /
                     fmt::format("subdivkit-bench-{}.glb", std::chrono::steady_clock::now().time_since_epoch().count());

    std::vector<Config> configs;
    opts.on_row = [&](const compare::Row& row, const core::TriMesh& mesh) {
        // Metrics again (repeats − 1 more times), for their median.
        std::vector<double> metric_ms{row.metrics_ms};
        std::vector<std::vector<OpenMesh::Vec3d>> all_normals;
        for (const auto& n : row.normals)
            all_normals.push_back(compare::compute_normals(mesh, n.method, opts.sphere));
        for (int r = 1; r < args.repeats; ++r) {
            const auto t0 = std::chrono::steady_clock::now();
            for (const auto& normals : all_normals) {
                metrics::vertex_normal_error(mesh, normals, opts.sphere);
                metrics::interpolated_normal_error(mesh, normals, opts.sphere, opts.normal_density);
            }
            const auto e = metrics::sphere_error(mesh, opts.sphere, opts.error);
            const auto q = metrics::triangle_quality(mesh);
            const double ms = elapsed_ms(t0);
            if (!std::isfinite(e.max_deviation) || q.valence.empty())
                core::fail<core::InvalidInput>("bench: metrics failed on ", row.scheme, " level ", row.level);
            metric_ms.push_back(ms);
        }
        for (const auto& n : row.normals) {
            Config c;
            c.scheme = row.scheme;
            c.family = row.family;
            c.base = row.base;
            c.normals = std::string(compare::to_string(n.method));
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
            c.t_metrics = compare::median(metric_ms);
            const auto buffers =
                core::to_indexed_buffers(mesh, all_normals[&n - row.normals.data()]);
            std::vector<double> export_ms, render_ms;
            for (int r = 0; r < args.repeats; ++r) {
                if (!args.no_export) {
                    const auto t0 = std::chrono::steady_clock::now();
                    io::write_gltf(glb, buffers);
                    export_ms.push_back(elapsed_ms(t0));
                }
                if (args.render_size > 0) {
                    const auto t0 = std::chrono::steady_clock::now();
                    const auto image = raster::render(buffers, sc);
                    render_ms.push_back(elapsed_ms(t0));
                    if (image.rgb.empty()) core::fail<core::InvalidInput>("bench: empty render");
                }
            }
            c.t_export = compare::median(export_ms);
            c.t_render = compare::median(render_ms);
            configs.push_back(c);
        }
    };
    try {
        compare::run_sweep(opts);
    } catch (...) {
        std::error_code ignored;
        std::filesystem::remove(glb, ignored);
        throw;
    }
    std::error_code ignored;
    std::filesystem::remove(glb, ignored);

    mark_pareto(configs, args.metric);
    const PendingOutput pending(args.output);
    compare::write_text_file(args.output, to_csv(configs, args.metric));
    fmt::print("wrote {} ({} configurations, median of {} runs per stage)\n", args.output,
               configs.size(), args.repeats);
    if (!args.plot.empty()) {
        const auto csv = temporary_path(args.plot, ".csv");
        compare::write_text_file(csv, to_csv(configs, args.metric));
        try {
            run_plot("pareto", csv, args.plot);
        } catch (...) {
            std::filesystem::remove(csv);
            throw;
        }
        std::filesystem::remove(csv);
        fmt::print("wrote {}\n", args.plot);
    }

    fmt::print("\nPareto front ({} against total time = subdivide + normals + export + render):\n",
               args.metric);
    fmt::print("  {:<12} {:<11} {:>2} {:<8} {:>7} {:>11} {:>10} {:>10} {:>10} {:>10} {:>10}\n",
               "scheme", "base", "L", "normals", "faces", args.metric, "total ms", "subdiv", "normals",
               "export", "render");
    std::vector<const Config*> front;
    for (const Config& c : configs)
        if (c.pareto) front.push_back(&c);
    std::sort(front.begin(), front.end(), [](auto* a, auto* b) { return a->total() < b->total(); });
    for (const Config* c : front)
        fmt::print("  {:<12} {:<11} {:>2} {:<8} {:>7} {:>11.4e} {:>10.3f} {:>10.3f} {:>10.3f} {:>10.3f} "
                   "{:>10.3f}\n",
                   c->scheme, c->base, c->level, c->normals, c->faces, error_of(*c, args.metric),
                   c->total(), c->t_subdivide, c->t_normals, c->t_export, c->t_render);
    const Config* best = nullptr;
    for (const Config& c : configs)
        if (error_of(c, args.metric) <= args.target && (!best || c.total() < best->total())) best = &c;
    if (best)
        fmt::print("\nFastest configuration with {} <= {}: {} on the {}, level {}, {} normals: "
                   "{} faces, {} = {:.4e}, {:.3f} ms in total\n",
                   args.metric, args.target, best->scheme, best->base, best->level, best->normals,
                   best->faces, args.metric, error_of(*best, args.metric), best->total());
    else
        fmt::print("\nNo configuration reaches {} <= {}; try deeper --levels.\n", args.metric, args.target);
}

}  // namespace

void add_bench_command(CLI::App& app) {
    auto args = std::make_shared<BenchArgs>();
    auto* cmd = app.add_subcommand(
        "bench", "Run time against error: median time per stage of every scheme x base x level x "
                 "normal method, a Pareto front, and the fastest configuration for a target error");
    cmd->add_option("--schemes", args->schemes, "As for compare (all, ours, reference, or names)")
        ->capture_default_str();
    cmd->add_option("--bases", args->bases, "Comma-separated base solids, or all")->capture_default_str();
    cmd->add_option("--levels", args->levels, "N or A-B (inclusive)")->capture_default_str();
    cmd->add_option("--normals", args->normals, "Comma-separated: uniform, area, angle, max, analytic; all")
        ->capture_default_str();
    cmd->add_option("--repeats", args->repeats, "Timed runs per stage; the median is reported")
        ->capture_default_str();
    cmd->add_option("--metric", args->metric,
                    "Error the target applies to: max_dev, rms_dev, hausdorff, normal (interior max "
                    "angle, degrees)")
        ->capture_default_str();
    cmd->add_option("--target", args->target, "Target error for the fastest-configuration answer")
        ->capture_default_str();
    cmd->add_option("-o,--output", args->output, "CSV output")->capture_default_str();
    cmd->add_option("--plot", args->plot, "PNG Pareto plot: total time vs error (matplotlib)");
    cmd->add_option("--render-size", args->render_size,
                    "Render stage image side in pixels (0: no render stage)")
        ->capture_default_str();
    cmd->add_flag("--no-export", args->no_export, "Leave out the glTF export stage");
    cmd->callback([args] { run_bench(*args); });
}

}  // namespace subdivkit::cli
