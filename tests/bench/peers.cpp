// The peer comparison: the contestants, the runner and the table. Every contestant builds
// the level-L sphere from the lecture's tetrahedron, single-threaded unless its name says
// otherwise; every output is checked (face count, closed manifold, vertices on the sphere)
// outside the timed region.

#include "peers.h"
#include "peers_check.h"

#include "subdivkit/compare/references.h"
#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/core/topology.h"
#include "subdivkit/normals/face_average.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/sphere/direct.h"
#include "subdivkit/subdiv/subdivide.h"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <span>
#include <sstream>
#include <utility>
#include <vector>

#include <sys/resource.h>
#include <time.h>

namespace subdivkit::bench::peers {

Contestant cgal_ptq_contestant();  // bench_peers_cgal.cpp

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// CPU time of the whole process (all threads, user + system), milliseconds.
double process_cpu_ms() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

/// Resident bytes now (VmRSS) and at most so far (VmHWM), from /proc/self/status.
std::uint64_t status_kb(const char* field) {
    std::FILE* f = std::fopen("/proc/self/status", "r");
    if (!f) return 0;
    char line[256];
    std::uint64_t kb = 0;
    const std::size_t n = std::strlen(field);
    while (std::fgets(line, sizeof line, f))
        if (std::strncmp(line, field, n) == 0) kb = std::strtoull(line + n, nullptr, 10);
    std::fclose(f);
    return kb;
}

template <class Mesh>
Check check_openmesh(const Mesh& mesh, std::uint64_t want_faces) {
    Check c;
    c.faces = mesh.n_faces();
    c.closed = core::is_closed_manifold(mesh) && core::euler_characteristic(mesh) == 2;
    for (auto v : mesh.vertices())
        c.max_radial_error = std::max(c.max_radial_error,
                                      std::abs(core::to_vec3d(mesh.point(v)).norm() - 1.0));
    const double tol = std::is_same_v<typename Mesh::Point::value_type, float> ? 1e-6 : 1e-12;
    c.ok = c.closed && c.faces == want_faces && c.max_radial_error < tol;
    if (c.faces != want_faces) c.note = "wrong face count";
    else if (!c.closed) c.note = "not a closed manifold";
    else if (!(c.max_radial_error < tol)) c.note = "off the sphere";
    return c;
}

template <class Mesh>
Contestant generic(std::string key, std::string name, subdiv::Scheme scheme) {
    auto mesh = std::make_shared<Mesh>();
    Contestant c;
    c.key = std::move(key);
    c.name = std::move(name);
    c.scheme = scheme == subdiv::Scheme::midpoint ? "1to4" : "1to3";
    c.run = [mesh, scheme](int level) {
        *mesh = shapes::tetrahedron<Mesh>();
        subdiv::subdivide(*mesh, scheme, level, subdiv::SphereProjection(core::unit_sphere()));
    };
    c.check = [mesh, scheme](int level) {
        return check_openmesh(*mesh,
                              expected_faces(level, scheme == subdiv::Scheme::midpoint ? 4 : 3));
    };
    c.release = [mesh] { *mesh = Mesh(); };
    return c;
}

Contestant direct(int threads) {
    auto out = std::make_shared<core::MeshBuffers>();
    Contestant c;
    c.key = threads == 1 ? "direct" : "direct-2t";
    c.name = threads == 1 ? "ours: direct sphere path (buffers + analytic normals)"
                          : "ours: direct sphere path, 2 threads";
    c.scheme = "1to4";
    c.run = [out, threads](int level) {
        sphere::direct_sphere({.level = level, .threads = threads}, *out);
    };
    c.check = [out](int level) {
        const float* p = out->positions.data();
        const auto point = [p](std::uint64_t i) { return p + 3 * i; };
        return check_indexed(out->vertex_count(), out->indices, point, expected_faces(level, 4));
    };
    // The buffers are kept (reused by the next run): that is the direct path's warm mode.
    c.release = [] {};
    return c;
}

/// Uniform face-average vertex normals of the generic midpoint sphere: through its halfedges
/// (vertex_normals) or, with `flat`, from its flat arrays (vertex_normals_uniform over the
/// double points and the index triples, bit for bit the same normals).
Contestant face_average_normals(bool flat) {
    auto mesh = std::make_shared<core::TriMesh>();
    auto arrays =
        std::make_shared<std::pair<std::vector<core::Vec3>, std::vector<std::uint32_t>>>();
    auto normals = std::make_shared<std::vector<OpenMesh::Vec3d>>();
    Contestant c;
    c.key = flat ? "flat-normals" : "face-normals";
    c.name = flat ? "ours: face-average vertex normals (uniform), connectivity-free"
                  : "ours: face-average vertex normals (uniform) of the generic mesh";
    c.scheme = "normals";
    c.prepare = [mesh, arrays, flat](int level) {
        *mesh = shapes::tetrahedron<core::TriMesh>();
        subdiv::subdivide(*mesh, subdiv::Scheme::midpoint, level,
                          subdiv::SphereProjection(core::unit_sphere()));
        if (flat) *arrays = {core::points_of(*mesh), core::to_indexed_buffers(*mesh).indices};
    };
    c.run = [mesh, arrays, normals, flat](int) {
        *normals = flat ? normals::vertex_normals_uniform(arrays->first, arrays->second)
                        : normals::vertex_normals(*mesh, normals::Weighting::uniform);
    };
    c.check = [mesh, normals](int level) {
        Check k;
        k.faces = mesh->n_faces();
        k.closed = true;
        // On a sphere about the origin every vertex normal points along its vertex.
        double worst = 0;
        for (auto v : mesh->vertices())
            worst = std::max(worst, ((*normals)[v.idx()] - mesh->point(v)).norm());
        k.max_radial_error = worst;
        k.ok = k.faces == expected_faces(level, 4) && worst < 0.1;
        if (!k.ok) k.note = "normals do not point outwards";
        return k;
    };
    c.release = [mesh, arrays, normals] {
        *mesh = core::TriMesh();
        *arrays = {};
        *normals = {};
    };
    return c;
}

// OpenSubdiv: Far Loop topology refined uniformly, varying (linear) interpolation of the
// points level by level, every level's points normalised: the same midpoint 1→4 sphere.
Contestant opensubdiv() {
    auto st = std::make_shared<compare::OsdRefinement>();
    Contestant c;
    c.key = "osd";
    c.name = "OpenSubdiv Far: Loop topology + varying interpolation + normalise";
    c.scheme = "1to4";
    c.run = [st](int level) {
        const auto& d = shapes::tetrahedron_data();
        std::vector<std::array<double, 3>> points;
        for (const auto& p : d.vertices) points.push_back({p[0], p[1], p[2]});
        *st = compare::osd_refine(points, d.triangles, level, compare::OsdWeights::linear,
                                  [](std::span<compare::OsdPoint> level_points) {
                                      for (auto& p : level_points) {
                                          const double s = 1.0 / std::sqrt(p.x * p.x + p.y * p.y +
                                                                           p.z * p.z);
                                          p.x *= s;
                                          p.y *= s;
                                          p.z *= s;
                                      }
                                  });
    };
    c.check = [st](int level) {
        const auto fine = st->finest();
        const auto point = [fine](std::uint64_t i) {
            const auto& p = fine[i];
            return std::array<double, 3>{p.x, p.y, p.z};
        };
        return check_indexed(fine.size(), st->finest_triangles(), point, expected_faces(level, 4));
    };
    c.release = [st] { *st = compare::OsdRefinement(); };
    return c;
}

Contestant openmesh_loop() {
    auto mesh = std::make_shared<core::TriMesh>();
    Contestant c;
    c.key = "om-loop";
    c.name = "OpenMesh Subdivider::Uniform::LoopT, then projection";
    c.scheme = "1to4";
    c.run = [mesh](int level) {
        *mesh = shapes::tetrahedron<core::TriMesh>();
        compare::om_loop(*mesh, level);
        for (auto v : mesh->vertices()) mesh->set_point(v, mesh->point(v).normalized());
    };
    c.check = [mesh](int level) { return check_openmesh(*mesh, expected_faces(level, 4)); };
    c.release = [mesh] { *mesh = core::TriMesh(); };
    return c;
}

// One memcpy of the direct path's output bytes (float32 positions and normals, uint32 indices).
struct CopyState {
    std::unique_ptr<char[]> src, dst;
    std::size_t bytes = 0;
};

Contestant copy_output() {
    auto st = std::make_shared<CopyState>();
    Contestant c;
    c.key = "memcpy";
    c.name = "memcpy of the direct path's output bytes";
    c.scheme = "copy";
    c.prepare = [st](int level) {
        const std::size_t bytes = sphere::direct_size({.level = level}).output_bytes;
        if (bytes != st->bytes) {
            st->src.reset(new char[bytes]);
            st->dst.reset(new char[bytes]);  // left untouched: a fresh process faults it in
            st->bytes = bytes;
            for (std::size_t i = 0; i < bytes; ++i) st->src[i] = static_cast<char>(i * 131u);
        }
    };
    c.run = [st](int) { std::memcpy(st->dst.get(), st->src.get(), st->bytes); };
    c.check = [st](int level) {
        Check k;
        k.faces = expected_faces(level, 4);
        k.closed = true;
        k.ok = std::memcmp(st->dst.get(), st->src.get(), st->bytes) == 0;
        if (!k.ok) k.note = "copy differs";
        return k;
    };
    c.release = [] {};
    return c;
}

const Contestant& find(const std::vector<Contestant>& all, const std::string& key) {
    for (const auto& c : all)
        if (c.key == key) return c;
    std::string keys;
    for (const auto& c : all) keys += (keys.empty() ? "" : ", ") + c.key;
    core::fail<core::InvalidInput>("peers: unknown contestant '", key, "' (expected ", keys, ")");
}

std::vector<std::string> split_list(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    std::string item;
    while (std::getline(in, item, ','))
        if (!item.empty()) out.push_back(item);
    return out;
}

/// Runs `argv` and returns its standard output (the arguments are ids and numbers only).
std::string capture(const std::vector<std::string>& argv) {
    std::string cmd;
    for (const auto& a : argv) cmd += "'" + a + "' ";
    std::FILE* p = popen(cmd.c_str(), "r");
    if (!p) core::fail<core::IOError>("peers: cannot start ", argv.front());
    std::string out;
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    pclose(p);
    return out;
}

}  // namespace

std::vector<Contestant> contestants() {
    std::vector<Contestant> all;
    all.push_back(generic<core::TriMesh>("midpoint", "ours: midpoint_1to4, OpenMesh double mesh",
                                         subdiv::Scheme::midpoint));
    all.push_back(generic<core::TriMeshF>("midpoint-f", "ours: midpoint_1to4, OpenMesh float mesh",
                                          subdiv::Scheme::midpoint));
    all.push_back(generic<core::TriMesh>("centroid", "ours: centroid_1to3, double mesh",
                                         subdiv::Scheme::centroid));
    all.push_back(generic<core::TriMesh>("incenter", "ours: incenter_1to3, double mesh",
                                         subdiv::Scheme::incenter));
    all.push_back(direct(1));
    all.push_back(direct(2));
    all.push_back(face_average_normals(false));
    all.push_back(face_average_normals(true));
    all.push_back(opensubdiv());
    all.push_back(cgal_ptq_contestant());
    all.push_back(openmesh_loop());
    all.push_back(copy_output());
    return all;
}

int run_cold_child(const std::string& key, int level) {
    const auto all = contestants();
    const Contestant& c = find(all, key);
    if (c.prepare) c.prepare(level);
    const std::uint64_t rss0 = status_kb("VmRSS:");
    const double cpu0 = process_cpu_ms();
    const auto t0 = Clock::now();
    c.run(level);
    const double ms = ms_since(t0), cpu = process_cpu_ms() - cpu0;
    const std::uint64_t hwm = status_kb("VmHWM:");
    const Check k = c.check(level);
    std::printf("peer-cold %.4f %.4f %llu %llu %d\n", ms, cpu,
                static_cast<unsigned long long>((hwm > rss0 ? hwm - rss0 : 0) * 1024),
                static_cast<unsigned long long>(k.faces), k.ok ? 1 : 0);
    return k.ok ? 0 : 1;
}

std::vector<Measurement> run_peers(const PeerOptions& opts) {
    const auto all = contestants();
    std::vector<const Contestant*> chosen;
    if (opts.only.empty())
        for (const auto& c : all) chosen.push_back(&c);
    else
        for (const auto& key : split_list(opts.only)) chosen.push_back(&find(all, key));
    for (int level : opts.levels)
        if (level < 0 || level > 11)
            core::fail<core::InvalidInput>("peers: level ", level, " is outside 0..11");
    if (opts.repeats < 1) core::fail<core::InvalidInput>("peers: --repeats must be >= 1");

    std::vector<Measurement> rows;
    for (int level : opts.levels)
        for (const Contestant* c : chosen) {
            // The 1→3 operators triple the faces per level; they run at the same levels and
            // are compared per output face.
            Measurement m;
            m.key = c->key;
            m.name = c->name;
            m.scheme = c->scheme;
            m.level = level;
            std::vector<double> times, cpu_times;
            for (int r = 0; r < opts.repeats; ++r) {
                if (c->prepare) c->prepare(level);
                const double cpu0 = process_cpu_ms();
                const auto t0 = Clock::now();
                c->run(level);
                times.push_back(ms_since(t0));
                cpu_times.push_back(process_cpu_ms() - cpu0);
                if (r == 0) m.check = c->check(level);
                if (r + 1 < opts.repeats) c->release();
            }
            c->release();
            std::sort(times.begin(), times.end());
            m.warm_ms = times[times.size() / 2];
            std::sort(cpu_times.begin(), cpu_times.end());
            m.warm_cpu_ms = cpu_times[cpu_times.size() / 2];
            m.faces = m.check.faces;
            if (opts.cold && opts.cold_command) {
                const std::string line = capture(opts.cold_command(c->key, level));
                unsigned long long peak = 0, faces = 0;
                int ok = 0;
                double ms = 0, cpu = 0;
                if (std::sscanf(line.c_str(), "peer-cold %lf %lf %llu %llu %d", &ms, &cpu, &peak,
                                &faces, &ok) == 5) {
                    m.cold_ms = ms;
                    m.cold_cpu_ms = cpu;
                    m.peak_bytes = peak;
                    if (!ok) {
                        m.check.ok = false;
                        m.check.note += " (fresh process: check failed)";
                    }
                } else {
                    m.check.note += " (fresh process gave no result)";
                }
            }
            if (opts.progress)
                opts.progress(fmt::format(
                    "{:<14} level {:>2}: warm {:9.3f} ms ({:9.3f} cpu), cold "
                    "{:9.3f} ms ({:9.3f} cpu), peak {:7.1f} MB, {}",
                    m.key, level, m.warm_ms, m.warm_cpu_ms, m.cold_ms, m.cold_cpu_ms,
                    double(m.peak_bytes) / 1e6, m.check.ok ? "ok" : "FAILED " + m.check.note));
            rows.push_back(std::move(m));
        }
    return rows;
}

std::string format_table(const std::vector<Measurement>& rows) {
    std::string out;
    out +=
        "| level | contestant | faces | warm CPU ms | warm wall ms | cold CPU ms | cold wall ms "
        "| ns/face (warm CPU) | peak MB | check |\n";
    out += "|---:|---|---:|---:|---:|---:|---:|---:|---:|---|\n";
    for (const auto& m : rows)
        out += fmt::format(
            "| {} | {} | {} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.2f} | {:.1f} | {} |\n",
            m.level, m.name, m.faces, m.warm_cpu_ms, m.warm_ms, m.cold_cpu_ms, m.cold_ms,
            m.faces ? 1e6 * m.warm_cpu_ms / double(m.faces) : 0.0, double(m.peak_bytes) / 1e6,
            m.check.ok ? "ok" : "FAILED: " + m.check.note);
    // Ratios of the targets, from the same run.
    const auto at = [&rows](const std::string& key, int level) -> const Measurement* {
        for (const auto& m : rows)
            if (m.key == key && m.level == level) return &m;
        return nullptr;
    };
    std::vector<int> levels;
    for (const auto& m : rows)
        if (std::find(levels.begin(), levels.end(), m.level) == levels.end())
            levels.push_back(m.level);
    struct Ratio {
        const char* what;
        const char* ours;
        const char* peer;
        bool per_face;
        bool cold;
        double target;
    };
    const Ratio ratios[] = {
        {"midpoint_1to4 (double) / OpenSubdiv", "midpoint", "osd", false, false, 0.8},
        {"midpoint_1to4 (double) / OpenSubdiv, cold", "midpoint", "osd", false, true, 0.8},
        {"midpoint_1to4 (double) / OpenMesh LoopT", "midpoint", "om-loop", false, false, 0.2},
        {"midpoint_1to4 (double) / CGAL PTQ", "midpoint", "cgal-ptq", false, false, 0.0},
        {"centroid_1to3 / midpoint_1to4, per face", "centroid", "midpoint", true, false, 1.5},
        {"incenter_1to3 / midpoint_1to4, per face", "incenter", "midpoint", true, false, 1.5},
        {"direct path / memcpy of its output", "direct", "memcpy", false, false, 4.0},
        {"direct path / memcpy of its output, cold", "direct", "memcpy", false, true, 4.0},
        {"direct path 2 threads / 1 thread", "direct-2t", "direct", false, false, 1.0},
        {"face-average normals / direct path", "face-normals", "direct", false, false, 2.0},
        {"face-average normals, connectivity-free / direct path", "flat-normals", "direct", false,
         false, 2.0},
    };
    out += "\n| ratio (ours / peer) | target |";
    for (int l : levels) out += fmt::format(" L{} |", l);
    out += "\n|---|---:|";
    for (std::size_t i = 0; i < levels.size(); ++i) out += "---:|";
    out += "\n";
    for (const auto& r : ratios) {
        out += fmt::format("| {} | {} |", r.what,
                           r.target > 0 ? fmt::format("≤ {}", r.target) : "—");
        for (int l : levels) {
            const Measurement *a = at(r.ours, l), *b = at(r.peer, l);
            // CPU time, except where threads are compared (wall time).
            const bool wall = std::string(r.ours) == "direct-2t";
            const auto time_of = [&](const Measurement* m) {
                return wall ? (r.cold ? m->cold_ms : m->warm_ms)
                            : (r.cold ? m->cold_cpu_ms : m->warm_cpu_ms);
            };
            const double ta = a ? time_of(a) : 0.0;
            const double tb = b ? time_of(b) : 0.0;
            if (!a || !b || ta <= 0 || tb <= 0 || (r.per_face && (!a->faces || !b->faces))) {
                out += " — |";
                continue;
            }
            const double ratio = r.per_face ? (ta / double(a->faces)) / (tb / double(b->faces))
                                            : ta / tb;
            out += fmt::format(" {:.2f}{} |", ratio, r.target > 0 && ratio > r.target ? " ✗" : "");
        }
        out += "\n";
    }
    // Peak memory: ours against OpenSubdiv's; the direct path against its output bytes.
    out += "\n| peak memory | target |";
    for (int l : levels) out += fmt::format(" L{} |", l);
    out += "\n|---|---:|";
    for (std::size_t i = 0; i < levels.size(); ++i) out += "---:|";
    out += "\n| midpoint_1to4 (double) / OpenSubdiv | ≤ 1 |";
    for (int l : levels) {
        const Measurement *a = at("midpoint", l), *b = at("osd", l);
        out += a && b && b->peak_bytes
                   ? fmt::format(" {:.2f} |", double(a->peak_bytes) / double(b->peak_bytes))
                   : " — |";
    }
    out += "\n| direct path / its output bytes | ≤ 1.3 |";
    for (int l : levels) {
        const Measurement* a = at("direct", l);
        const double bytes = double(sphere::direct_size({.level = l}).output_bytes);
        out += a && a->peak_bytes ? fmt::format(" {:.2f} |", double(a->peak_bytes) / bytes)
                                  : " — |";
    }
    out += "\n";
    return out;
}

}  // namespace subdivkit::bench::peers
