// The scheme registry of compare and bench: the lecture's three operators and our √3, each
// with sphere projection of its new vertices, beside the reference schemes of OpenSubdiv,
// CGAL and OpenMesh (reference_*.cpp), each followed by projecting every vertex.

#include "subdivkit/compare/schemes.h"

#include "subdivkit/core/error.h"
#include "subdivkit/sphere/base.h"
#include "subdivkit/subdiv/split.h"
#include "subdivkit/subdiv/sqrt3.h"

#include <algorithm>
#include <array>
#include <limits>
#include <sstream>

namespace subdivkit::compare {

namespace {

/// One of the lecture's operators (checked input, as midpoint_1to4 and the others).
template <subdiv::Scheme S>
void ours_step(core::TriMesh& m, const core::Sphere& s) {
    subdiv::refine_once(m, S, subdiv::SphereProjection(s));
}
void sqrt3_step(core::TriMesh& m, const core::Sphere& s) {
    subdiv::sqrt3_refine(m, subdiv::SphereProjection(s));
}

constexpr std::array<SchemeInfo, 10> kSchemes{{
    {"midpoint", "ours", "lecture: edge midpoints, 1->4", 4, true,
     ours_step<subdiv::Scheme::midpoint>},
    {"centroid", "ours", "lecture: face centroid, 1->3", 3, true,
     ours_step<subdiv::Scheme::centroid>},
    {"incenter", "ours", "lecture: face incenter, 1->3", 3, true,
     ours_step<subdiv::Scheme::incenter>},
    {"sqrt3", "ours", "centroid 1->3 then flip old edges (Kobbelt topology, no smoothing)", 3, true,
     sqrt3_step},
    {"osd-loop", "opensubdiv", "Loop, OpenSubdiv Far TopologyRefiner + PrimvarRefiner", 4, false,
     detail::osd_loop_step},
    {"cgal-loop", "cgal", "Loop, CGAL Subdivision_method_3", 4, false, detail::cgal_loop_step},
    {"cgal-sqrt3", "cgal", "sqrt(3), CGAL Subdivision_method_3", 3, false, detail::cgal_sqrt3_step},
    {"om-loop", "openmesh", "Loop, OpenMesh Subdivider::Uniform::LoopT", 4, false,
     detail::om_loop_step},
    {"om-sqrt3", "openmesh", "sqrt(3), OpenMesh Subdivider::Uniform::Sqrt3T", 3, false,
     detail::om_sqrt3_step},
    {"om-butterfly", "openmesh", "modified butterfly, OpenMesh ModifiedButterflyT", 4, true,
     detail::om_butterfly_step},
}};

std::vector<std::string_view> split_list(std::string_view list) {
    std::vector<std::string_view> out;
    std::size_t start = 0;
    while (start <= list.size()) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        std::string_view item = list.substr(start, comma - start);
        while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
        while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
        if (!item.empty()) out.push_back(item);
        start = comma + 1;
    }
    return out;
}

}  // namespace

std::span<const SchemeInfo> schemes() { return kSchemes; }

const SchemeInfo& find_scheme(std::string_view name) {
    for (const SchemeInfo& s : kSchemes)
        if (s.name == name) return s;
    std::ostringstream names;
    for (const SchemeInfo& s : kSchemes) names << (&s == kSchemes.data() ? "" : ", ") << s.name;
    core::fail<core::InvalidInput>("unknown scheme '", name, "' (expected ", names.str(),
                                   ", or all, ours, reference)");
}

std::vector<const SchemeInfo*> parse_scheme_list(std::string_view list) {
    std::vector<const SchemeInfo*> out;
    const auto add = [&](const SchemeInfo& s) {
        if (std::find(out.begin(), out.end(), &s) != out.end())
            core::fail<core::InvalidInput>("scheme '", s.name, "' is listed twice");
        out.push_back(&s);
    };
    for (std::string_view item : split_list(list)) {
        if (item == "all" || item == "ours" || item == "reference") {
            for (const SchemeInfo& s : kSchemes)
                if (item == "all" || (item == "ours") == (s.family == "ours")) add(s);
        } else {
            add(find_scheme(item));
        }
    }
    if (out.empty()) core::fail<core::InvalidInput>("the scheme list '", list, "' is empty");
    return out;
}

std::vector<shapes::Base> parse_base_list(std::string_view list) {
    std::vector<shapes::Base> out;
    for (std::string_view item : split_list(list)) {
        if (item == "all") {
            for (auto b :
                 {shapes::Base::tetrahedron, shapes::Base::octahedron, shapes::Base::icosahedron})
                if (std::find(out.begin(), out.end(), b) == out.end()) out.push_back(b);
            continue;
        }
        const auto b = shapes::parse_base(item);
        if (std::find(out.begin(), out.end(), b) != out.end())
            core::fail<core::InvalidInput>("base '", item, "' is listed twice");
        out.push_back(b);
    }
    if (out.empty()) core::fail<core::InvalidInput>("the base list '", list, "' is empty");
    return out;
}

LevelRange parse_level_range(std::string_view text, int limit) {
    const auto parse_int = [&](std::string_view t) {
        int v = 0;
        if (t.empty() || t.size() > 3) v = -1;
        for (char ch : t) {
            if (ch < '0' || ch > '9') {
                v = -1;
                break;
            }
            v = 10 * v + (ch - '0');
        }
        if (v < 0)
            core::fail<core::InvalidInput>("levels '", text, "' are not N or A-B with 0 <= A <= B");
        return v;
    };
    const std::size_t dash = text.find('-');
    LevelRange r;
    if (dash == std::string_view::npos) {
        r.min = r.max = parse_int(text);
    } else {
        r.min = parse_int(text.substr(0, dash));
        r.max = parse_int(text.substr(dash + 1));
    }
    if (r.min > r.max)
        core::fail<core::InvalidInput>("levels '", text, "': ", r.min, " is above ", r.max);
    if (r.max > limit)
        core::fail<core::InvalidInput>("levels '", text, "': level ", r.max, " is above the limit ",
                                       limit);
    return r;
}

std::uint64_t refined_faces(const SchemeInfo& scheme, std::uint64_t faces, int levels) {
    if (levels < 0) core::fail<core::InvalidInput>("refined_faces: negative level ", levels);
    constexpr auto max = std::numeric_limits<std::uint64_t>::max();
    const auto k = static_cast<std::uint64_t>(scheme.face_factor);
    for (int i = 0; i < levels; ++i) faces = faces > max / k ? max : faces * k;
    return faces;
}

void project_all(core::TriMesh& mesh, const core::Sphere& sphere) {
    const subdiv::SphereProjection project(sphere);
    for (auto v : mesh.vertices()) mesh.set_point(v, project(mesh.point(v)));
}

core::TriMesh refine(const SchemeInfo& scheme, shapes::Base base, int levels,
                     const core::Sphere& sphere) {
    if (levels < 0) core::fail<core::InvalidInput>("refine: level ", levels, " is negative");
    auto mesh = sphere::base_mesh(base, sphere);
    for (int i = 0; i < levels; ++i) scheme.step(mesh, sphere);
    return mesh;
}

}  // namespace subdivkit::compare
