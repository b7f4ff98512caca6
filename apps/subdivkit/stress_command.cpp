// subdivkit stress: every scheme × base × precision × placement refined as deep as the budget
// allows, every sphere-mesh invariant checked per level, and the deepest stable level of each.

#include "commands.h"
#include "interrupt.h"
#include "progress.h"
#include "resumable.h"
#include "subdivkit/memory/budget.h"

#include "subdivkit/core/error.h"
#include "subdivkit/stress/stress.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace subdivkit::cli {

namespace {

struct StressArgs {
    std::vector<std::string> schemes{"midpoint", "centroid", "incenter"};
    std::vector<std::string> bases{"tetrahedron", "octahedron", "icosahedron"};
    std::vector<std::string> precisions{"float", "double"};
    std::vector<double> radii{1e-6, 1.0, 1e6};
    std::vector<std::string> centres{"origin", "far"};
    int rotations = 1;
    std::uint64_t seed = 20240613;
    std::uint64_t max_faces = 4'194'304;
    double max_memory_mib = 0;
    std::uint64_t self_intersection_faces = 20'000;
    int threads = 0;
    double tolerance = 4.0;
    std::string format = "table";
    bool levels = false;
    std::string output;
    bool resume = false;
};

OpenMesh::Vec3d parse_centre(const std::string& s) {
    if (s == "origin") return {0.0, 0.0, 0.0};
    if (s == "far") return {1e6, 1e6, 1e6};
    OpenMesh::Vec3d c;
    std::istringstream in(s);
    char sep1 = 0, sep2 = 0;
    if (!(in >> c[0] >> sep1 >> c[1] >> sep2 >> c[2]) || sep1 != ':' || sep2 != ':' ||
        !(in >> std::ws).eof())
        core::fail<core::InvalidInput>("--centres: '", s,
                                       "' is not origin, far or x:y:z (e.g. 1e6:0:0)");
    return c;
}

void run_stress_command(const StressArgs& args) {
    stress::StressOptions o;
    o.schemes.clear();
    for (const auto& s : args.schemes) o.schemes.push_back(subdiv::parse_scheme(s));
    o.bases.clear();
    for (const auto& b : args.bases) o.bases.push_back(shapes::parse_base(b));
    o.precisions.clear();
    for (const auto& p : args.precisions) o.precisions.push_back(stress::parse_precision(p));
    o.radii = args.radii;
    o.centres.clear();
    for (const auto& c : args.centres) o.centres.push_back(parse_centre(c));
    o.rotations = args.rotations;
    o.seed = args.seed;
    if (args.max_faces < 4)
        core::fail<core::InvalidInput>("--max-faces ", args.max_faces, " is below 4");
    o.max_faces = args.max_faces;
    o.self_intersection_faces = args.self_intersection_faces;
    o.radial_tolerance = args.tolerance;
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    o.threads = args.threads > 0 ? args.threads : static_cast<int>(hw);
    if (args.threads < 0)
        core::fail<core::InvalidInput>("--threads ", args.threads, " is negative");
    if (args.max_memory_mib < 0)
        core::fail<core::InvalidInput>("--max-memory ", args.max_memory_mib, " is negative");
    // Each worker holds one configuration: by default they share half the available memory.
    o.max_memory = args.max_memory_mib > 0
                       ? static_cast<std::uint64_t>(args.max_memory_mib * 1024 * 1024)
                       : memory::available_bytes() / 2 / static_cast<std::uint64_t>(o.threads);
    if (args.format != "table" && args.format != "csv" && args.format != "json")
        core::fail<core::InvalidInput>("--format '", args.format, "' is not table, csv or json");

    if (args.resume) {
        if (args.format != "csv")
            core::fail<core::InvalidInput>("--resume writes CSV rows: give --format csv");
        run_resumable(stress::sweep_plan(o), args.output, o.threads);
        return;
    }
    Progress progress("stress");
    o.progress = progress.sink();
    const auto report = stress::run_stress(o);
    progress.finish();
    const std::string text = args.format == "json"  ? stress::to_json(report)
                             : args.format == "csv" ? stress::to_csv(report)
                                                    : stress::to_table(report, args.levels);
    if (args.output.empty()) {
        std::fwrite(text.data(), 1, text.size(), stdout);
    } else {
        write_file_atomically(args.output, text);
        std::size_t stable = 0;
        for (const auto& c : report.configs) stable += c.deepest_stable >= 0 ? 1 : 0;
        fmt::print(
            "wrote {}: {} configurations ({} stable at level 0 or deeper), {} levels, "
            "{:.1f} s\n",
            args.output, report.configs.size(), stable, report.levels_checked, report.seconds);
    }
}

}  // namespace

void add_stress_command(CLI::App& app) {
    auto a = std::make_shared<StressArgs>();
    auto* cmd = app.add_subcommand(
        "stress",
        "Refine every scheme x base x precision x placement as deep as the budget "
        "allows and check every invariant per level");
    cmd->add_option("--schemes", a->schemes, "Schemes: midpoint, centroid, incenter")
        ->delimiter(',')
        ->capture_default_str();
    cmd->add_option("--bases", a->bases, "Base solids: tetrahedron, octahedron, icosahedron")
        ->delimiter(',')
        ->capture_default_str();
    cmd->add_option("--precisions", a->precisions, "Mesh point types: float, double")
        ->delimiter(',')
        ->capture_default_str();
    cmd->add_option("--radii", a->radii, "Sphere radii")->delimiter(',')->capture_default_str();
    cmd->add_option("--centres", a->centres, "Sphere centres: origin, far (1e6, 1e6, 1e6) or x:y:z")
        ->delimiter(',')
        ->capture_default_str();
    cmd->add_option("--rotations", a->rotations,
                    "Random rotations of the base per radius and centre, besides none")
        ->capture_default_str();
    cmd->add_option("--seed", a->seed, "Seed of the rotations")->capture_default_str();
    cmd->add_option("--max-faces", a->max_faces, "No level beyond this many faces")
        ->capture_default_str();
    cmd->add_option("--max-memory", a->max_memory_mib,
                    "MiB one configuration may use (default: half the available memory, shared "
                    "by the threads)");
    cmd->add_option("--self-intersection-faces", a->self_intersection_faces,
                    "Run CGAL's self-intersection test on levels up to this many faces")
        ->capture_default_str();
    cmd->add_option("--threads", a->threads, "Worker threads (default: all cores)");
    cmd->add_option("--tolerance", a->tolerance, "Radial error limit, in eps * (1 + |c|inf / r)")
        ->capture_default_str();
    cmd->add_option("--format", a->format, "table, csv or json")->capture_default_str();
    cmd->add_flag("--levels", a->levels, "Table: one line per level as well");
    cmd->add_option("-o,--output", a->output, "Write the report to this file (atomically)");
    add_resume_options(cmd, a->resume, nullptr);
    cmd->callback([a] { run_stress_command(*a); });
}

}  // namespace subdivkit::cli
