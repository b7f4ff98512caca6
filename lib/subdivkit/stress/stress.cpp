// The stress runner: configurations, the level loop, the determinism pass.
//
// Each job is one (scheme, base, placement); its float and double meshes are refined in lock
// step, one kernel call per level (split_1to4 / split_1to3 with SphereProjection, exactly what
// subdivide runs), so that the same vertices can be compared across precisions. The final
// level's arrays are reserved once, as subdivide does, so no level reallocates.

#include "subdivkit/stress/stress.h"

#include "subdivkit/core/error.h"
#include "subdivkit/core/parallel.h"
#include "subdivkit/core/topology.h"
#include "subdivkit/stress/checks.h"
#include "subdivkit/subdiv/projectors.h"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <new>
#include <optional>
#include <sstream>

namespace subdivkit::stress {

namespace {

constexpr double kPi = 3.14159265358979323846;

double eps_of(Precision p) {
    return p == Precision::single ? double{std::numeric_limits<float>::epsilon()}
                                  : std::numeric_limits<double>::epsilon();
}

std::size_t point_bytes(Precision p) { return p == Precision::single ? 12 : 24; }

struct Job {
    subdiv::Scheme scheme;
    shapes::Base base;
    Placement placement;
};

subdiv::Counts base_counts(shapes::Base base) {
    const auto& d = shapes::solid_data(base);
    const std::uint64_t v = d.vertices.size(), f = d.triangles.size();
    return {v, core::genus0_edges(v, f), f};
}

/// Bytes one level of a job holds: its meshes and the checks' arrays (geometry copy, corner
/// buckets, the previous level's points).
std::uint64_t level_bytes(const subdiv::Counts& c, const std::vector<Precision>& precisions) {
    std::uint64_t bytes = 0;
    for (auto p : precisions)
        bytes += subdiv::estimated_mesh_bytes(c, point_bytes(p)) + c.vertices * point_bytes(p);
    bytes += c.vertices * (24 + 8) + c.faces * (12 + 24);
    return bytes;
}

std::uint64_t splitmix(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double unit_double(std::uint64_t& state) {
    return static_cast<double>(splitmix(state) >> 11) * 0x1.0p-53;
}

template <class Mesh>
Mesh placed_solid(shapes::Base base, const Placement& pl, std::uint64_t seed,
                  const subdiv::SphereProjection& project) {
    Mesh mesh = shapes::make_solid<Mesh>(base);
    const auto& d = shapes::solid_data(base);
    std::optional<std::array<double, 9>> rot;
    if (pl.rotation > 0) rot = random_rotation(seed, pl.rotation);
    for (std::size_t i = 0; i < d.vertices.size(); ++i) {
        OpenMesh::Vec3d u = d.vertices[i];
        if (rot) {
            const auto& m = *rot;
            u = {m[0] * u[0] + m[1] * u[1] + m[2] * u[2], m[3] * u[0] + m[4] * u[1] + m[5] * u[2],
                 m[6] * u[0] + m[7] * u[1] + m[8] * u[2]};
        }
        // The base solid on the sphere, computed in double and rounded once to the mesh's type.
        const OpenMesh::Vec3d p = project(pl.centre + pl.radius * u);
        mesh.set_point(typename Mesh::VertexHandle(static_cast<int>(i)),
                       core::from_vec3d<typename Mesh::Point>(p));
    }
    return mesh;
}

template <class Mesh>
std::vector<typename Mesh::Point> copy_points(const Mesh& mesh) {
    return {mesh.points(), mesh.points() + mesh.n_vertices()};
}

template <class Mesh>
bool points_kept(const Mesh& mesh, const std::vector<typename Mesh::Point>& old) {
    return mesh.n_vertices() >= old.size() &&
           std::memcmp(mesh.points(), old.data(), old.size() * sizeof(old[0])) == 0;
}

void join(std::string& to, const std::string& what) {
    if (!to.empty()) to += "; ";
    to += what;
}

std::string fmt_num(double x) {
    std::ostringstream os;
    os.precision(3);
    os << x;
    return os.str();
}

/// The checks of one level; `failure` gets every invariant that does not hold.
template <class Mesh>
LevelResult measure(const Mesh& mesh, int level, Precision precision, const Placement& pl,
                    const StressOptions& opts, Geometry& g) {
    LevelResult r;
    r.level = level;
    g = geometry_of(mesh);
    r.vertices = g.points.size();
    r.faces = g.faces.size();
    const double eps = eps_of(precision);
    const core::Sphere sphere{pl.centre, pl.radius};
    r.radial_eps = max_relative_radial_error(g.points, sphere) / eps;
    const double cmax =
        std::max({std::abs(pl.centre[0]), std::abs(pl.centre[1]), std::abs(pl.centre[2])});
    r.radial_limit_eps = opts.radial_tolerance * (1.0 + cmax / pl.radius);
    const auto classes = classify_faces(g, pl.centre);
    r.degenerate = classes.degenerate;
    r.inverted = classes.inverted;
    r.min_angle_deg = min_angle_degrees(g);
    const auto topo = check_topology(g);
    r.closed_manifold = topo.closed_manifold;
    r.oriented = topo.oriented;
    r.euler = topo.euler;
    if (topo.closed_manifold && classes.degenerate == 0 && r.faces <= opts.self_intersection_faces)
        r.self_intersections = static_cast<long long>(count_self_intersections(g));
    r.hash = mesh_hash(mesh);

    if (!topo.closed_manifold) join(r.failure, "not a closed 2-manifold: " + topo.problem);
    else if (!topo.oriented) join(r.failure, "inconsistent orientation: " + topo.problem);
    if (topo.euler != 2) join(r.failure, "Euler characteristic " + std::to_string(topo.euler));
    if (r.degenerate) join(r.failure, std::to_string(r.degenerate) + " degenerate faces");
    if (r.inverted) join(r.failure, std::to_string(r.inverted) + " inverted faces");
    if (r.self_intersections > 0)
        join(r.failure, std::to_string(r.self_intersections) + " self-intersecting face pairs");
    if (!(r.radial_eps <= r.radial_limit_eps))
        join(r.failure, "radial error " + fmt_num(r.radial_eps) + " eps over the limit " +
                            fmt_num(r.radial_limit_eps));
    return r;
}

double divergence(const Geometry& single, const Geometry& dbl, double radius) {
    double worst = 0;
    const std::size_t n = std::min(single.points.size(), dbl.points.size());
    for (std::size_t i = 0; i < n; ++i)
        worst = std::max(worst, (single.points[i] - dbl.points[i]).norm());
    return worst / radius / double{std::numeric_limits<float>::epsilon()};
}

struct JobPlan {
    int max_level = 0;
    std::string stop_reason;  ///< why max_level + 1 is not run
};

JobPlan plan(const Job& job, const StressOptions& opts, std::uint64_t max_memory) {
    JobPlan p;
    const auto c0 = base_counts(job.base);
    for (int level = 1;; ++level) {
        const auto c = subdiv::refined_counts(job.scheme, c0, level);
        if (c.faces > opts.max_faces) {
            p.stop_reason = "level " + std::to_string(level) + " would have " +
                            std::to_string(c.faces) + " faces, over --max-faces " +
                            std::to_string(opts.max_faces);
            break;
        }
        const std::uint64_t bytes = level_bytes(c, opts.precisions);
        if (max_memory > 0 && bytes > max_memory) {
            p.stop_reason = "level " + std::to_string(level) + " needs about " +
                            std::to_string(bytes >> 20) + " MiB, over --max-memory " +
                            std::to_string(max_memory >> 20) + " MiB";
            break;
        }
        p.max_level = level;
    }
    return p;
}

/// One precision's state in a job.
template <class Mesh>
struct Track {
    Mesh mesh;
    bool alive = true;
    std::string error;  // the exception that stopped it
};

/// Runs one job. `results[p]` gets precision opts.precisions[p]'s levels. With `measure_levels`
/// false only the hashes are computed (the determinism pass).
void run_job(const Job& job, const StressOptions& opts, std::uint64_t max_memory,
             bool measure_levels, std::vector<ConfigResult>& results) {
    const JobPlan jp = plan(job, opts, max_memory);
    const subdiv::SphereProjection project(core::Sphere{job.placement.centre,
                                                        job.placement.radius});
    std::optional<Track<core::TriMeshF>> single;
    std::optional<Track<core::TriMesh>> dbl;
    std::size_t single_slot = 0, double_slot = 0;
    for (std::size_t i = 0; i < opts.precisions.size(); ++i) {
        auto& cr = results[i];
        cr.scheme = job.scheme;
        cr.base = job.base;
        cr.precision = opts.precisions[i];
        cr.placement = job.placement;
        if (opts.precisions[i] == Precision::single) {
            single_slot = i;
            single.emplace();
        } else {
            double_slot = i;
            dbl.emplace();
        }
    }
    const auto last = subdiv::refined_counts(job.scheme, base_counts(job.base), jp.max_level);
    auto start = [&](auto& track) {
        using Mesh = std::remove_reference_t<decltype(track.mesh)>;
        try {
            track.mesh = placed_solid<Mesh>(job.base, job.placement, opts.seed, project);
            track.mesh.reserve(last.vertices, last.edges, last.faces);
        } catch (const std::exception& e) {
            track.alive = false;
            track.error = std::string("level 0: ") + e.what();
        }
    };
    if (single) start(*single);
    if (dbl) start(*dbl);

    Geometry g_single, g_double;
    for (int level = 0; level <= jp.max_level; ++level) {
        auto step = [&](auto& track, std::size_t slot, Precision prec, Geometry& g) -> bool {
            auto& cr = results[slot];
            if (!track.alive) return false;
            std::vector<typename std::remove_reference_t<decltype(track.mesh)>::Point> old;
            if (level > 0) {
                if (measure_levels) old = copy_points(track.mesh);
                try {
                    subdiv::refine_once(track.mesh, job.scheme, project, {.validate = false});
                } catch (const std::bad_alloc&) {
                    track.alive = false;
                    track.error = "level " + std::to_string(level) + ": out of memory";
                    return false;
                } catch (const std::exception& e) {
                    track.alive = false;
                    track.error = "level " + std::to_string(level) + ": " + e.what();
                    return false;
                }
            }
            if (!measure_levels) {
                LevelResult r;
                r.level = level;
                r.hash = mesh_hash(track.mesh);
                cr.levels.push_back(r);
                return true;
            }
            LevelResult r = measure(track.mesh, level, prec, job.placement, opts, g);
            if (level > 0) {
                r.old_vertices_kept = points_kept(track.mesh, old);
                if (!r.old_vertices_kept) join(r.failure, "old vertices moved");
            }
            cr.levels.push_back(std::move(r));
            return true;
        };
        const bool have_single = single && step(*single, single_slot, Precision::single, g_single);
        const bool have_double = dbl && step(*dbl, double_slot, Precision::double_, g_double);
        if (measure_levels && have_single && have_double) {
            const double d = divergence(g_single, g_double, job.placement.radius);
            results[single_slot].levels.back().divergence_eps = d;
            results[double_slot].levels.back().divergence_eps = d;
        }
        if (!have_single && !have_double) break;
    }
    for (std::size_t i = 0; i < opts.precisions.size(); ++i) {
        auto& cr = results[i];
        const bool is_single = opts.precisions[i] == Precision::single;
        const std::string& error = is_single ? single->error : dbl->error;
        cr.next_failure = error.empty() ? jp.stop_reason : error;
    }
}

/// Marks the levels whose second run (`second`, made on `how`) gave other bytes.
void compare_hashes(ConfigResult& first, const ConfigResult& second, const std::string& how) {
    auto& levels = first.levels;
    for (std::size_t l = 0; l < levels.size(); ++l) {
        levels[l].deterministic = l < second.levels.size() &&
                                  second.levels[l].hash == levels[l].hash;
        if (!levels[l].deterministic)
            join(levels[l].failure,
                 "not deterministic: the second run (" + how + ") gave other bytes");
    }
}

/// The jobs of a run in report order: scheme, then base, then placement.
std::vector<Job> jobs_of(const StressOptions& opts) {
    std::vector<Job> jobs;
    for (auto s : opts.schemes)
        for (auto b : opts.bases)
            for (const auto& p : placements(opts)) jobs.push_back({s, b, p});
    return jobs;
}

/// A job's sweep key, e.g. "midpoint/tetrahedron/r=1e-06/c=0:0:0/rot=1" (shortest round-trip
/// numbers, so distinct placements have distinct keys).
std::string key_of(const Job& j) {
    const auto& p = j.placement;
    return fmt::format("{}/{}/r={}/c={}:{}:{}/rot={}", subdiv::to_string(j.scheme),
                       shapes::to_string(j.base), p.radius, p.centre[0], p.centre[1], p.centre[2],
                       p.rotation);
}

void summarize(ConfigResult& cr) {
    cr.deepest_stable = -1;
    for (const auto& l : cr.levels) {
        if (!l.failure.empty()) {
            cr.next_failure = "level " + std::to_string(l.level) + ": " + l.failure;
            return;
        }
        cr.deepest_stable = l.level;
    }
}

/// body(j) for every job j, on `threads` threads (core::parallel_for, one job a chunk).
template <class F>
void for_each_job(std::size_t n, int threads, F&& body) {
    core::parallel_for(n, 1, threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t j = begin; j < end; ++j) body(j);
    });
}

void validate(const StressOptions& o) {
    if (o.schemes.empty() || o.bases.empty() || o.precisions.empty() || o.radii.empty() ||
        o.centres.empty())
        core::fail<core::InvalidInput>(
            "stress: every list (schemes, bases, precisions, radii, "
            "centres) needs at least one entry");
    for (double r : o.radii)
        if (!(r > 0.0) || !std::isfinite(r))
            core::fail<core::InvalidInput>("stress: radius ", r,
                                           " is not a positive finite number");
    for (const auto& c : o.centres)
        if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]))
            core::fail<core::InvalidInput>("stress: centre (", c, ") is not finite");
    if (o.threads < 1) core::fail<core::InvalidInput>("stress: threads ", o.threads, " is below 1");
    if (o.rotations < 0)
        core::fail<core::InvalidInput>("stress: rotations ", o.rotations, " is negative");
    if (!(o.radial_tolerance > 0.0))
        core::fail<core::InvalidInput>("stress: radial tolerance ", o.radial_tolerance,
                                       " is not positive");
    for (std::size_t i = 0; i < o.precisions.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (o.precisions[i] == o.precisions[j])
                core::fail<core::InvalidInput>("stress: precision ", to_string(o.precisions[i]),
                                               " is listed twice");
}

}  // namespace

std::string_view to_string(Precision p) { return p == Precision::single ? "float" : "double"; }

Precision parse_precision(std::string_view name) {
    if (name == "float") return Precision::single;
    if (name == "double") return Precision::double_;
    core::fail<core::InvalidInput>("unknown precision '", name, "' (expected float or double)");
}

std::string Placement::name() const {
    std::ostringstream os;
    os << "r=" << radius << " c=(" << centre[0] << "," << centre[1] << "," << centre[2]
       << ") rot=" << rotation;
    return os.str();
}

std::vector<Placement> placements(const StressOptions& opts) {
    std::vector<Placement> out;
    for (double r : opts.radii)
        for (const auto& c : opts.centres)
            for (int k = 0; k <= opts.rotations; ++k) out.push_back({r, c, k});
    return out;
}

std::array<double, 9> random_rotation(std::uint64_t seed, int k) {
    std::uint64_t state = seed ^ (0xD1B54A32D192ED03ull * static_cast<std::uint64_t>(k));
    const double u1 = unit_double(state), u2 = unit_double(state), u3 = unit_double(state);
    // Shoemake (1992): a uniformly distributed unit quaternion from three uniform numbers.
    const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
    const double x = a * std::sin(2 * kPi * u2), y = a * std::cos(2 * kPi * u2);
    const double z = b * std::sin(2 * kPi * u3), w = b * std::cos(2 * kPi * u3);
    return {1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
            2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
            2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
}

StressReport run_stress(const StressOptions& opts) {
    validate(opts);
    const auto t0 = std::chrono::steady_clock::now();
    StressReport report;
    report.options = opts;
    report.max_memory = opts.max_memory;

    const std::vector<Job> jobs = jobs_of(opts);
    const std::size_t np = opts.precisions.size();

    report.threads_first = opts.threads;
    report.threads_second = opts.threads == 1 ? 2 : 1;
    report.configs.resize(jobs.size() * np);
    {
        core::ProgressStage progress(opts.progress, "configurations", jobs.size());
        for_each_job(jobs.size(), report.threads_first, [&](std::size_t j) {
            std::vector<ConfigResult> out(np);
            run_job(jobs[j], opts, report.max_memory, true, out);
            for (std::size_t p = 0; p < np; ++p) report.configs[j * np + p] = std::move(out[p]);
            progress.advance();
        });
    }

    // The second run: the same refinements on another number of workers, hashes only.
    std::vector<ConfigResult> again(jobs.size() * np);
    {
        core::ProgressStage progress(opts.progress, "configurations rerun", jobs.size());
        for_each_job(jobs.size(), report.threads_second, [&](std::size_t j) {
            std::vector<ConfigResult> out(np);
            run_job(jobs[j], opts, report.max_memory, false, out);
            for (std::size_t p = 0; p < np; ++p) again[j * np + p] = std::move(out[p]);
            progress.advance();
        });
    }
    const std::string second_run = std::to_string(report.threads_second) + " threads";
    for (std::size_t i = 0; i < report.configs.size(); ++i) {
        compare_hashes(report.configs[i], again[i], second_run);
        report.levels_checked += report.configs[i].levels.size();
        summarize(report.configs[i]);
    }
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return report;
}

sweep::Plan sweep_plan(const StressOptions& opts) {
    validate(opts);
    auto jobs = std::make_shared<const std::vector<Job>>(jobs_of(opts));
    sweep::Plan plan;
    plan.kind = "stress";
    plan.columns = csv_columns();
    for (const auto& j : *jobs) plan.keys.push_back(key_of(j));
    plan.run = [jobs, opts](std::size_t i) {
        if (i >= jobs->size())
            core::fail<core::InvalidInput>("stress sweep: configuration ", i, " of ", jobs->size(),
                                           " does not exist");
        const Job& job = (*jobs)[i];
        const std::size_t np = opts.precisions.size();
        std::vector<ConfigResult> first(np), again(np);
        run_job(job, opts, opts.max_memory, true, first);
        // The determinism check: the same refinements again, on another thread.
        std::exception_ptr error;
        std::thread second([&] {
            try {
                run_job(job, opts, opts.max_memory, false, again);
            } catch (...) {
                error = std::current_exception();
            }
        });
        second.join();
        if (error) std::rethrow_exception(error);
        std::vector<std::string> rows;
        for (std::size_t p = 0; p < np; ++p) {
            compare_hashes(first[p], again[p], "another thread");
            summarize(first[p]);
            for (const auto& l : first[p].levels) rows.push_back(csv_row(first[p], l));
        }
        return rows;
    };
    return plan;
}

}  // namespace subdivkit::stress
