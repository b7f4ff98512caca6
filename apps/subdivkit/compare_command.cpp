// subdivkit compare: every scheme × base × level measured against the sphere, as a table, CSV
// or JSON, with optional plots (matplotlib) and a contact sheet (our rasterizer).

#include "commands.h"
#include "compare_support.h"
#include "interrupt.h"
#include "progress.h"
#include "resumable.h"

#include "subdivkit/compare/report.h"
#include "subdivkit/compare/schemes.h"
#include "subdivkit/compare/sheet.h"
#include "subdivkit/compare/sweep.h"
#include "subdivkit/compare/sweep_plan.h"
#include "subdivkit/core/error.h"
#include "subdivkit/raster/image.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

namespace subdivkit::cli {

namespace {

struct CompareArgs {
    std::string schemes = "midpoint,centroid,incenter,sqrt3";
    std::string bases = "tetrahedron";
    std::string levels = "0-5";
    std::string normals = "all";
    std::string format = "table";
    std::string output;
    std::string plot;
    std::string sheet;
    int hausdorff_samples = 4096;
    int quadrature_splits = 2;
    int normal_density = 4;
    int repeats = 1;
    bool resume = false;
    int threads = 0;
};

void run_compare(const CompareArgs& args) {
    compare::SweepOptions opts;
    opts.schemes = compare::parse_scheme_list(args.schemes);
    opts.bases = compare::parse_base_list(args.bases);
    const auto levels = compare::parse_level_range(args.levels);
    opts.min_level = levels.min;
    opts.max_level = levels.max;
    opts.normals = compare::parse_normal_list(args.normals);
    opts.error.hausdorff_samples = args.hausdorff_samples;
    opts.error.quadrature_splits = args.quadrature_splits;
    opts.normal_density = args.normal_density;
    opts.repeats = args.repeats;
    const auto format = compare::parse_format(args.format);
    if (!args.plot.empty() && opts.normals.empty())
        core::fail<core::InvalidInput>("--plot needs at least one normal method");
    require_sweep_memory(opts);
    if (args.resume) {
        if (format != compare::Format::csv)
            core::fail<core::InvalidInput>("--resume writes CSV rows: give --format csv");
        if (!args.plot.empty() || !args.sheet.empty())
            core::fail<core::InvalidInput>(
                "--resume writes rows only: leave out --plot and --sheet");
        run_resumable(compare::sweep_plan(opts), args.output, args.threads);
        return;
    }

    // The contact sheet keeps one mesh per row: schemes × bases down, levels across.
    std::vector<core::TriMesh> kept;
    if (!args.sheet.empty()) {
        kept.reserve(opts.schemes.size() * opts.bases.size() *
                     static_cast<std::size_t>(levels.max - levels.min + 1));
        opts.on_row = [&](const compare::Row&, const core::TriMesh& mesh) { kept.push_back(mesh); };
    }
    Progress progress("compare");
    opts.progress = progress.sink();
    const auto rows = compare::run_sweep(opts);
    progress.finish();

    const std::string text = compare::format_rows(rows, format);
    if (args.output.empty()) {
        std::fwrite(text.data(), 1, text.size(), stdout);
    } else {
        const PendingOutput pending(args.output);
        compare::write_text_file(args.output, text);
        fmt::print("wrote {} ({} rows)\n", args.output, rows.size());
    }
    if (!args.plot.empty()) {
        const auto csv = temporary_path(args.plot, ".csv");
        const PendingOutput pending(csv);
        compare::write_text_file(csv, compare::format_rows(rows, compare::Format::csv));
        try {
            run_plot("compare", csv, args.plot);
        } catch (...) {
            std::filesystem::remove(csv);
            throw;
        }
        std::filesystem::remove(csv);
        fmt::print("wrote {}\n", args.plot);
    }
    if (!args.sheet.empty()) {
        std::vector<const core::TriMesh*> cells;
        for (const auto& m : kept) cells.push_back(&m);
        const auto image = compare::contact_sheet(cells, levels.max - levels.min + 1);
        const PendingOutput pending(args.sheet);
        raster::write_png(args.sheet, image);
        fmt::print("wrote {} ({} x {} cells: rows scheme x base in order, columns levels {}-{})\n",
                   args.sheet, opts.schemes.size() * opts.bases.size(), levels.max - levels.min + 1,
                   levels.min, levels.max);
    }
}

}  // namespace

void add_compare_command(CLI::App& app) {
    auto args = std::make_shared<CompareArgs>();
    auto* cmd = app.add_subcommand(
        "compare",
        "Measure schemes x bases x levels against the sphere: geometric error, area, "
        "volume, normal angles, triangle quality, time");
    cmd->add_option(
           "--schemes", args->schemes,
           "Comma-separated: midpoint, centroid, incenter, sqrt3 (ours), osd-loop, "
           "cgal-loop, cgal-sqrt3, om-loop, om-sqrt3, om-butterfly; or all, ours, reference")
        ->capture_default_str();
    cmd->add_option("--bases", args->bases,
                    "Comma-separated: tetrahedron, octahedron, icosahedron, or all")
        ->capture_default_str();
    cmd->add_option("--levels", args->levels, "N or A-B (inclusive)")->capture_default_str();
    cmd->add_option(
           "--normals", args->normals,
           "Comma-separated vertex-normal methods: uniform, area, angle, max, analytic; all; none")
        ->capture_default_str();
    cmd->add_option("--format", args->format, "table, csv or json")->capture_default_str();
    cmd->add_option("-o,--output", args->output, "Write the report here instead of stdout");
    cmd->add_option(
        "--plot", args->plot,
        "PNG: error vs faces (log-log) and error vs time, one line per scheme (matplotlib)");
    cmd->add_option("--sheet", args->sheet, "PNG contact sheet of every mesh (our rasterizer)");
    cmd->add_option("--hausdorff-samples", args->hausdorff_samples,
                    "Fibonacci sphere points for the sphere-to-mesh Hausdorff side")
        ->capture_default_str();
    cmd->add_option("--quadrature-splits", args->quadrature_splits,
                    "Each triangle is cut into N^2 pieces for the mean/RMS deviation integrals")
        ->capture_default_str();
    cmd->add_option("--normal-density", args->normal_density,
                    "Interpolated-normal samples: N^2 per triangle")
        ->capture_default_str();
    cmd->add_option("--repeats", args->repeats,
                    "Timed runs of each chain and normal computation; the median is reported")
        ->capture_default_str();
    add_resume_options(cmd, args->resume, &args->threads);
    cmd->callback([args] { run_compare(*args); });
}

}  // namespace subdivkit::cli
