// Stress report formats: a fixed-width table, CSV (one row per level) and JSON.

#include "subdivkit/stress/stress.h"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

namespace subdivkit::stress {

namespace {

std::string config_name(const ConfigResult& c) {
    return fmt::format("{} {} {}", subdiv::to_string(c.scheme), shapes::to_string(c.base),
                       to_string(c.precision));
}

std::string short_placement(const Placement& p) {
    const bool origin = p.centre[0] == 0 && p.centre[1] == 0 && p.centre[2] == 0;
    const std::string centre =
        origin ? "0" : fmt::format("({:g},{:g},{:g})", p.centre[0], p.centre[1], p.centre[2]);
    return fmt::format("r={:g} c={} rot={}", p.radius, centre, p.rotation);
}

std::string si(long long n) { return n < 0 ? "-" : std::to_string(n); }
std::string div(double d) { return d < 0 ? "-" : fmt::format("{:.3g}", d); }

const LevelResult* at_level(const ConfigResult& c, int level) {
    for (const auto& l : c.levels)
        if (l.level == level) return &l;
    return nullptr;
}

}  // namespace

std::string to_table(const StressReport& r, bool levels) {
    std::string out;
    out += fmt::format("{:<30} {:<34} {:>6} {:>9} {:>10} {:>9} {:>9}  {}\n", "configuration",
                       "placement", "stable", "faces", "radial/eps", "min angle", "f-d/eps",
                       "next level fails because");
    for (const auto& c : r.configs) {
        const LevelResult* deepest = at_level(c, c.deepest_stable);
        out += fmt::format("{:<30} {:<34} {:>6} {:>9} {:>10} {:>9} {:>9}  {}\n", config_name(c),
                           short_placement(c.placement),
                           c.deepest_stable < 0 ? std::string("none")
                                                : std::to_string(c.deepest_stable),
                           deepest ? std::to_string(deepest->faces) : "-",
                           deepest ? fmt::format("{:.3g}", deepest->radial_eps) : "-",
                           deepest ? fmt::format("{:.3g}", deepest->min_angle_deg) : "-",
                           deepest ? div(deepest->divergence_eps) : "-", c.next_failure);
        if (!levels) continue;
        for (const auto& l : c.levels)
            out += fmt::format(
                "    level {:>2}: {:>8} faces  radial {:>9.3g} eps (limit {:.3g})  degenerate {}  "
                "inverted {}  min angle {:.4g}  manifold {}  oriented {}  euler {}  self-int {}  "
                "f-d {}  old kept {}  deterministic {}{}\n",
                l.level, l.faces, l.radial_eps, l.radial_limit_eps, l.degenerate, l.inverted,
                l.min_angle_deg, l.closed_manifold ? "yes" : "no", l.oriented ? "yes" : "no",
                l.euler, si(l.self_intersections), div(l.divergence_eps),
                l.old_vertices_kept ? "yes" : "no", l.deterministic ? "yes" : "no",
                l.failure.empty() ? "" : "  FAILS: " + l.failure);
    }
    out += fmt::format("{} configurations, {} levels checked, {:.1f} s (threads {} then {})\n",
                       r.configs.size(), r.levels_checked, r.seconds, r.threads_first,
                       r.threads_second);
    return out;
}

std::vector<std::string> csv_columns() {
    return {"scheme",
            "base",
            "precision",
            "radius",
            "centre_x",
            "centre_y",
            "centre_z",
            "rotation",
            "level",
            "vertices",
            "faces",
            "radial_eps",
            "radial_limit_eps",
            "degenerate",
            "inverted",
            "min_angle_deg",
            "closed_manifold",
            "oriented",
            "euler",
            "self_intersections",
            "divergence_eps",
            "old_vertices_kept",
            "deterministic",
            "hash",
            "stable",
            "deepest_stable",
            "failure"};
}

std::string csv_row(const ConfigResult& c, const LevelResult& l) {
    auto quote = [](const std::string& s) {
        std::string q = "\"";
        for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
        return q + "\"";
    };
    return fmt::format(
        "{},{},{},{:.17g},{:.17g},{:.17g},{:.17g},{},{},{},{},{:.6g},{:.6g},{},{},{:.6g},{},"
        "{},{},{},{:.6g},{},{},{:016x},{},{},{}",
        subdiv::to_string(c.scheme), shapes::to_string(c.base), to_string(c.precision),
        c.placement.radius, c.placement.centre[0], c.placement.centre[1], c.placement.centre[2],
        c.placement.rotation, l.level, l.vertices, l.faces, l.radial_eps, l.radial_limit_eps,
        l.degenerate, l.inverted, l.min_angle_deg, int{l.closed_manifold}, int{l.oriented}, l.euler,
        l.self_intersections, l.divergence_eps, int{l.old_vertices_kept}, int{l.deterministic},
        l.hash, int{l.failure.empty()}, c.deepest_stable, quote(l.failure));
}

std::string to_csv(const StressReport& r) {
    std::string out;
    for (const auto& name : csv_columns()) (out += out.empty() ? "" : ",") += name;
    out += '\n';
    for (const auto& c : r.configs)
        for (const auto& l : c.levels) (out += csv_row(c, l)) += '\n';
    return out;
}

std::string to_json(const StressReport& r) {
    using json = nlohmann::ordered_json;
    json doc;
    const auto& o = r.options;
    json schemes = json::array(), bases = json::array(), precisions = json::array(),
         centres = json::array();
    for (auto s : o.schemes) schemes.push_back(std::string(subdiv::to_string(s)));
    for (auto b : o.bases) bases.push_back(std::string(shapes::to_string(b)));
    for (auto p : o.precisions) precisions.push_back(std::string(to_string(p)));
    for (const auto& c : o.centres) centres.push_back({c[0], c[1], c[2]});
    doc["options"] = {{"schemes", schemes},
                      {"bases", bases},
                      {"precisions", precisions},
                      {"radii", o.radii},
                      {"centres", centres},
                      {"rotations", o.rotations},
                      {"seed", o.seed},
                      {"max_faces", o.max_faces},
                      {"max_memory", r.max_memory},
                      {"self_intersection_faces", o.self_intersection_faces},
                      {"radial_tolerance", o.radial_tolerance},
                      {"threads", {r.threads_first, r.threads_second}}};
    json configs = json::array();
    for (const auto& c : r.configs) {
        json levels = json::array();
        for (const auto& l : c.levels) {
            json row = {{"level", l.level},
                        {"vertices", l.vertices},
                        {"faces", l.faces},
                        {"radial_eps", l.radial_eps},
                        {"radial_limit_eps", l.radial_limit_eps},
                        {"degenerate", l.degenerate},
                        {"inverted", l.inverted},
                        {"min_angle_deg", l.min_angle_deg},
                        {"closed_manifold", l.closed_manifold},
                        {"oriented", l.oriented},
                        {"euler", l.euler},
                        {"self_intersections",
                         l.self_intersections < 0 ? json(nullptr) : json(l.self_intersections)},
                        {"divergence_eps",
                         l.divergence_eps < 0 ? json(nullptr) : json(l.divergence_eps)},
                        {"old_vertices_kept", l.old_vertices_kept},
                        {"deterministic", l.deterministic},
                        {"hash", fmt::format("{:016x}", l.hash)},
                        {"stable", l.failure.empty()},
                        {"failure", l.failure}};
            levels.push_back(std::move(row));
        }
        configs.push_back(
            {{"scheme", std::string(subdiv::to_string(c.scheme))},
             {"base", std::string(shapes::to_string(c.base))},
             {"precision", std::string(to_string(c.precision))},
             {"placement",
              {{"radius", c.placement.radius},
               {"centre", {c.placement.centre[0], c.placement.centre[1], c.placement.centre[2]}},
               {"rotation", c.placement.rotation}}},
             {"deepest_stable", c.deepest_stable},
             {"next_failure", c.next_failure},
             {"levels", std::move(levels)}});
    }
    doc["configs"] = std::move(configs);
    doc["levels_checked"] = r.levels_checked;
    doc["seconds"] = r.seconds;
    return doc.dump(1) + "\n";
}

}  // namespace subdivkit::stress
