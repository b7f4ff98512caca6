// subdivkit bench: run time against error. Sweeps scheme × base × level × normal method with
// repeats, times every stage of making and delivering a sphere (subdivide, normals, metrics,
// export, render; median of the repeats), writes CSV and a Pareto plot, and names the fastest
// configuration that meets a target error.

#include "commands.h"
#include "compare_support.h"
#include "interrupt.h"
#include "progress.h"
#include "resumable.h"

#include "subdivkit/compare/bench.h"
#include "subdivkit/compare/report.h"
#include "subdivkit/compare/schemes.h"
#include "subdivkit/compare/sweep.h"
#include "subdivkit/core/error.h"
#include "subdivkit/scene/scene.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <memory>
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
    bool resume = false;
    int threads = 0;
};

using compare::BenchRow;

double error_of(const BenchRow& c, const std::string& metric) {
    return compare::bench_error(c, metric);
}

std::string to_csv(const std::vector<BenchRow>& rows, const std::string& metric) {
    std::string out;
    for (const auto& c : compare::bench_csv_columns(true)) (out += out.empty() ? "" : ",") += c;
    out += '\n';
    for (const auto& r : rows) (out += compare::bench_csv_row(r, metric, true)) += '\n';
    return out;
}

void run_bench(const BenchArgs& args) {
    compare::BenchOptions bench;
    auto& opts = bench.sweep;
    opts.schemes = compare::parse_scheme_list(args.schemes);
    opts.bases = compare::parse_base_list(args.bases);
    const auto levels = compare::parse_level_range(args.levels);
    opts.min_level = levels.min;
    opts.max_level = levels.max;
    opts.normals = compare::parse_normal_list(args.normals);
    opts.repeats = args.repeats;
    bench.metric = args.metric;
    bench.render_size = args.render_size;
    bench.export_gltf = !args.no_export;
    compare::validate(bench);
    if (!(args.target > 0.0))
        core::fail<core::InvalidInput>("--target ", args.target, " is not positive");
    require_sweep_memory(opts);

    std::vector<BenchRow> configs;
    if (args.resume) {
        if (!args.plot.empty())
            core::fail<core::InvalidInput>(
                "--plot needs the pareto column, which --resume's "
                "rows file leaves out; plot without --resume");
        const auto text = run_resumable(compare::bench_plan(bench), args.output, args.threads);
        configs = compare::bench_rows_from_csv(text);
    } else {
        Progress progress("bench");
        bench.sweep.progress = progress.sink();
        configs = compare::run_bench(bench);
    }
    compare::mark_pareto(configs, args.metric);
    if (!args.resume) {
        const PendingOutput pending(args.output);
        compare::write_text_file(args.output, to_csv(configs, args.metric));
        fmt::print("wrote {} ({} configurations, median of {} runs per stage)\n", args.output,
                   configs.size(), args.repeats);
    }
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
               "scheme", "base", "L", "normals", "faces", args.metric, "total ms", "subdiv",
               "normals", "export", "render");
    std::vector<const BenchRow*> front;
    for (const BenchRow& c : configs)
        if (c.pareto) front.push_back(&c);
    std::sort(front.begin(), front.end(), [](auto* a, auto* b) { return a->total() < b->total(); });
    for (const BenchRow* c : front)
        fmt::print(
            "  {:<12} {:<11} {:>2} {:<8} {:>7} {:>11.4e} {:>10.3f} {:>10.3f} {:>10.3f} {:>10.3f} "
            "{:>10.3f}\n",
            c->scheme, c->base, c->level, c->normals, c->faces, error_of(*c, args.metric),
            c->total(), c->t_subdivide, c->t_normals, c->t_export, c->t_render);
    const BenchRow* best = nullptr;
    for (const BenchRow& c : configs)
        if (error_of(c, args.metric) <= args.target && (!best || c.total() < best->total()))
            best = &c;
    if (best)
        fmt::print(
            "\nFastest configuration with {} <= {}: {} on the {}, level {}, {} normals: "
            "{} faces, {} = {:.4e}, {:.3f} ms in total\n",
            args.metric, args.target, best->scheme, best->base, best->level, best->normals,
            best->faces, args.metric, error_of(*best, args.metric), best->total());
    else
        fmt::print("\nNo configuration reaches {} <= {}; try deeper --levels.\n", args.metric,
                   args.target);
}

}  // namespace

void add_bench_command(CLI::App& app) {
    auto args = std::make_shared<BenchArgs>();
    auto* cmd = app.add_subcommand(
        "bench",
        "Run time against error: median time per stage of every scheme x base x level x "
        "normal method, a Pareto front, and the fastest configuration for a target error");
    cmd->add_option("--schemes", args->schemes, "As for compare (all, ours, reference, or names)")
        ->capture_default_str();
    cmd->add_option("--bases", args->bases, "Comma-separated base solids, or all")
        ->capture_default_str();
    cmd->add_option("--levels", args->levels, "N or A-B (inclusive)")->capture_default_str();
    cmd->add_option("--normals", args->normals,
                    "Comma-separated: uniform, area, angle, max, analytic; all")
        ->capture_default_str();
    cmd->add_option("--repeats", args->repeats, "Timed runs per stage; the median is reported")
        ->capture_default_str();
    cmd->add_option(
           "--metric", args->metric,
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
    add_resume_options(cmd, args->resume, &args->threads);
    cmd->callback([args] { run_bench(*args); });
}

}  // namespace subdivkit::cli
