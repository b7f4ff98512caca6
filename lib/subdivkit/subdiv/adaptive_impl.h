#pragma once
// Template bodies of adaptive_1to4 and adaptive_1to3. Include adaptive.h, not this file.
//
// Both work on plain arrays (points in double precision, corner triples, a hash map from an
// undirected edge to its new vertex) and build the OpenMesh mesh only once the refinement has
// succeeded, so a selector, rule or projector that throws, or a budget that is exceeded,
// leaves the caller's mesh as it was.
//
// Red–green closure, as in Bank, Sherman & Weiser, "Refinement algorithms and data structures
// for regular local mesh refinement" (1983), and Verfürth's review (1996, §4.1): a red (1→4)
// face forces a neighbour with two or three split edges to red as well, an edge may be split
// at most once more on one side than on the other (1-irregularity), and the faces left with one
// split edge are closed green (1→2). The closure is a work list: when a face is split, only the
// faces across its three edges (and, across an edge that is itself half of a coarser edge, the
// coarser face) can have changed, and they are re-examined.

#include "subdivkit/core/error.h"
#include "subdivkit/core/mesh.h"
#include "subdivkit/core/topology.h"
#include "subdivkit/subdiv/adaptive.h"
#include "subdivkit/subdiv/split.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace subdivkit::subdiv::detail {

/// Key of the undirected edge {a, b}.
inline std::uint64_t edge_key(int a, int b) {
    if (a > b) std::swap(a, b);
    return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

/// A hash map from edge keys (edge_key of two vertex indices ≥ 0, so never all ones) to
/// values, open addressing with linear probing in two flat arrays: no node per entry, which is
/// what std::unordered_map spent most of the refinement's time allocating and chasing.
/// Entries are never erased.
template <class V>
class EdgeMap {
public:
    explicit EdgeMap(std::size_t expected = 0) { rehash(expected * 2 + 16); }

    V* find(std::uint64_t key) {
        for (std::size_t i = slot(key);; i = (i + 1) & mask_) {
            if (keys_[i] == key) return &values_[i];
            if (keys_[i] == kEmpty) return nullptr;
        }
    }
    const V* find(std::uint64_t key) const { return const_cast<EdgeMap*>(this)->find(key); }
    bool contains(std::uint64_t key) const { return find(key) != nullptr; }
    std::size_t size() const { return size_; }

    /// The value at `key`, inserted as `init` when absent; the bool says whether it was.
    std::pair<V*, bool> try_emplace(std::uint64_t key, const V& init) {
        if (2 * (size_ + 1) > keys_.size()) rehash(2 * keys_.size());
        for (std::size_t i = slot(key);; i = (i + 1) & mask_) {
            if (keys_[i] == key) return {&values_[i], false};
            if (keys_[i] == kEmpty) {
                keys_[i] = key;
                values_[i] = init;
                ++size_;
                return {&values_[i], true};
            }
        }
    }

private:
    static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

    std::size_t slot(std::uint64_t key) const {
        return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_);
    }

    void rehash(std::size_t want) {
        std::size_t n = 16;
        int bits = 4;
        while (n < want) n *= 2, ++bits;
        std::vector<std::uint64_t> keys(n, kEmpty);
        std::vector<V> values(n);
        keys.swap(keys_);
        values.swap(values_);
        mask_ = n - 1;
        shift_ = 64 - bits;
        size_ = 0;
        for (std::size_t i = 0; i < keys.size(); ++i)
            if (keys[i] != kEmpty) try_emplace(keys[i], values[i]);
    }

    std::vector<std::uint64_t> keys_;
    std::vector<V> values_;
    std::size_t mask_ = 0, size_ = 0;
    int shift_ = 60;
};

/// A face of an adaptive refinement: its corners (vertex indices, in order) and level.
struct AdaptiveTri {
    std::array<int, 3> v;
    int level = 0;
    bool leaf = true;                    // not split (yet)
    bool offered = false;                // already shown to the selector
    std::uint8_t hint = 0;               // a HintingSelector's hint for the children
    std::array<int, 3> mid{-1, -1, -1};  // the vertex splitting edge v[k]v[k+1], or −1
};

/// What red–green refinement keeps per undirected edge: the vertex splitting it (−1 while
/// whole) and the leaves on it (at most two: the mesh is manifold). One map for both, since
/// every step that asks for one asks for the other.
struct EdgeSlot {
    int mid = -1;
    std::array<int, 2> leaf{-1, -1};
};

/// The sizes of a refinement's arrays, from the previous refinement by the same instantiation
/// on this thread, so that a repeated refinement (a view per frame) reserves once instead of
/// growing and rehashing.
struct AdaptiveSizes {
    std::size_t points = 0, tris = 0, edges = 0;
};

/// The points of an adaptive refinement, in double precision, rounded as `Mesh` stores them.
template <class Mesh>
struct AdaptivePoints {
    std::vector<OpenMesh::Vec3d> p;
    const char* who;

    int add(const OpenMesh::Vec3d& x) {
        if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
            core::fail<core::InvalidInput>(who, ": new vertex ", p.size(), " is not finite (", x,
                                           ")");
        p.push_back(core::to_vec3d(core::from_vec3d<typename Mesh::Point>(x)));
        return static_cast<int>(p.size() - 1);
    }
};

/// Checks the input and reads its points and faces (corners from halfedge_handle(f)'s source).
template <class Mesh>
void read_adaptive_input(const Mesh& mesh, const AdaptiveOptions& opts, const char* who,
                         AdaptivePoints<Mesh>& points, std::vector<AdaptiveTri>& tris) {
    core::require_triangle_manifold(mesh, who);
    if (opts.max_level < 0)
        core::fail<core::InvalidInput>(who, ": max_level ", opts.max_level, " is negative");
    points.p.reserve(mesh.n_vertices());
    for (auto v : mesh.vertices()) points.p.push_back(core::to_vec3d(mesh.point(v)));
    tris.reserve(mesh.n_faces());
    for (auto f : mesh.faces()) {
        const auto h0 = mesh.halfedge_handle(f);
        const auto h1 = mesh.next_halfedge_handle(h0);
        tris.push_back({{mesh.from_vertex_handle(h0).idx(), mesh.to_vertex_handle(h0).idx(),
                         mesh.to_vertex_handle(h1).idx()}});
    }
}

/// Replaces `mesh` by the triangles `out` over `points` (old vertices first, same indices).
template <class Mesh>
void write_adaptive_output(Mesh& mesh, const AdaptivePoints<Mesh>& points,
                           const std::vector<std::array<int, 3>>& out, const char* who) {
    using VH = typename Mesh::VertexHandle;
    require_int_handles(who, points.p.size(), points.p.size() + out.size(), out.size());
    Mesh built;
    built.reserve(points.p.size(), points.p.size() + out.size(), out.size());
    for (const auto& x : points.p) built.add_vertex(core::from_vec3d<typename Mesh::Point>(x));
    for (std::size_t f = 0; f < out.size(); ++f) {
        const auto& t = out[f];
        if (!built.add_face(VH(t[0]), VH(t[1]), VH(t[2])).is_valid())
            core::fail<core::TopologyError>(who, ": output face ", f, " (", t[0], ", ", t[1], ", ",
                                            t[2], ") would make a non-manifold edge");
    }
    mesh = std::move(built);
}

template <class Mesh, class Rule, class Select, class Project>
class RedGreen {
public:
    RedGreen(const Mesh& mesh, const Rule& rule, const Select& select, const Project& project,
             const AdaptiveOptions& opts, const char* who)
        : rule_(rule), select_(select), project_(project), opts_(opts), who_(who) {
        points_.who = who;
        read_adaptive_input(mesh, opts, who, points_, tris_);
        start();
    }

    RedGreen(const AdaptiveArrays& input, const Rule& rule, const Select& select,
             const Project& project, const AdaptiveOptions& opts, const char* who)
        : rule_(rule), select_(select), project_(project), opts_(opts), who_(who) {
        points_.who = who;
        if (opts.max_level < 0)
            core::fail<core::InvalidInput>(who, ": max_level ", opts.max_level, " is negative");
        const AdaptiveSizes& last = last_sizes();
        points_.p.reserve(std::max(input.points.size(), last.points));
        for (const auto& x : input.points) points_.add(x);
        tris_.reserve(std::max(input.triangles.size(), last.tris));
        const int n = static_cast<int>(input.points.size());
        for (const auto& t : input.triangles) {
            for (int v : t)
                if (v < 0 || v >= n)
                    core::fail<core::InvalidInput>(who, ": triangle corner ", v,
                                                   " is not one of the ", n, " points");
            tris_.push_back({t});
        }
        start();
    }

    AdaptiveStats run(Mesh& mesh) {
        const auto out = refine();
        write_adaptive_output(mesh, points_, out, who_);
        return stats_;
    }

    AdaptiveStats run(AdaptiveArrays& arrays) {
        arrays.triangles = refine();
        arrays.points = std::move(points_.p);
        return stats_;
    }

private:
    static AdaptiveSizes& last_sizes() {
        static thread_local AdaptiveSizes sizes;
        return sizes;
    }

    void start() {
        parent_.reserve(points_.p.capacity());
        parent_.assign(points_.p.size(), {-1, -1});
        edges_ = EdgeMap<EdgeSlot>(std::max(last_sizes().edges, 3 * tris_.size() / 2));
        leaves_ = tris_.size();
        for (int t = 0; t < static_cast<int>(tris_.size()); ++t) attach(t);
    }

    // Offers the face to the selector (with the hint its parent left, for a HintingSelector).
    bool offer(AdaptiveTri& tri) {
        const CandidateFace face{{points_.p[tri.v[0]], points_.p[tri.v[1]], points_.p[tri.v[2]]},
                                 tri.level,
                                 tri.v,
                                 tri.hint};
        if constexpr (HintingSelector<Select>) return select_(face, tri.hint);
        else return select_(face);
    }

    std::vector<std::array<int, 3>> refine() {
        for (int level = 0; level < opts_.max_level; ++level) {
            const int n = static_cast<int>(tris_.size());
            for (int t = 0; t < n; ++t) {
                AdaptiveTri& tri = tris_[t];
                if (!tri.leaf || tri.offered || tri.level > level) continue;
                tri.offered = true;
                if (!offer(tri)) continue;
                ++stats_.selected;
                split(t);
            }
            // The children of this level's splits are offered at the next level only, so an
            // edge is split at most twice before the closure runs.
            close();
        }
        // Green closure: a leaf with one split edge becomes two triangles through its midpoint.
        std::vector<std::array<int, 3>> out;
        out.reserve(leaves_ + leaves_ / 2);
        for (const AdaptiveTri& tri : tris_) {
            if (!tri.leaf) continue;
            if (tri.level > stats_.deepest) stats_.deepest = tri.level;
            int split_edge = -1, m = -1;
            for (int k = 0; k < 3; ++k) {
                const int mid = tri.mid[k];
                if (mid < 0) continue;
                if (split_edge >= 0)
                    core::fail<core::TopologyError>(who_,
                                                    ": internal error: a face kept two "
                                                    "split edges after the closure");
                split_edge = k, m = mid;
            }
            if (split_edge < 0) {
                out.push_back(tri.v);
                continue;
            }
            const int x = tri.v[split_edge], y = tri.v[(split_edge + 1) % 3],
                      z = tri.v[(split_edge + 2) % 3];
            out.push_back({x, m, z});
            out.push_back({m, y, z});
            ++stats_.green;
        }
        if (out.size() > opts_.max_faces) over_budget(out.size());
        last_sizes() = {points_.p.size(), tris_.size(), edges_.size()};
        return out;
    }

    void over_budget(std::uint64_t faces) const {
        core::fail<core::InvalidInput>(who_, ": the refinement needs more than ", faces,
                                       " faces, over the budget of ", opts_.max_faces);
    }

    // The vertex splitting edge {a, b}, or −1.
    int mid_of(int a, int b) const {
        const EdgeSlot* e = edges_.find(edge_key(a, b));
        return e ? e->mid : -1;
    }

    // Records leaf t on its three edges (at most two leaves per edge: the mesh is manifold).
    void attach(int t) {
        for (int k = 0; k < 3; ++k) attach_edge(t, tris_[t].v[k], tris_[t].v[(k + 1) % 3]);
    }

    // Records leaf t on edge {a, b}; returns the vertex splitting it, or −1.
    int attach_edge(int t, int a, int b) {
        EdgeSlot& e = *edges_.try_emplace(edge_key(a, b), EdgeSlot{}).first;
        auto& slot = e.leaf;
        if (slot[0] < 0) slot[0] = t;
        else if (slot[1] < 0) slot[1] = t;
        else core::fail<core::TopologyError>(who_, ": an edge has more than two faces");
        return e.mid;
    }

    // Takes leaf t off its edges; returns, per edge, its vertex (−1 while whole) and the other
    // leaf on it (−1 if none).
    void detach(int t, int (&mid)[3], int (&across)[3]) {
        for (int k = 0; k < 3; ++k) {
            EdgeSlot& e = *edges_.find(edge_key(tris_[t].v[k], tris_[t].v[(k + 1) % 3]));
            if (e.leaf[0] == t) e.leaf[0] = -1;
            if (e.leaf[1] == t) e.leaf[1] = -1;
            mid[k] = e.mid;
            across[k] = e.leaf[0] >= 0 ? e.leaf[0] : e.leaf[1];
        }
    }

    // The vertex on edge {a, b}, made by rule then projector now (`known` is what the edge's
    // slot held: −1 while it is whole).
    int midpoint(int a, int b, int known) {
        if (known >= 0) return known;
        const int lo = a < b ? a : b, hi = a < b ? b : a;
        const int m = points_.add(project_(rule_(points_.p[lo], points_.p[hi])));
        parent_.push_back({lo, hi});
        edges_.find(edge_key(a, b))->mid = m;
        return m;
    }

    void push_leaves_on(int a, int b) {
        if (const EdgeSlot* e = edges_.find(edge_key(a, b)))
            for (int t : e->leaf)
                if (t >= 0) work_.push_back(t);
    }

    // Splits leaf t 1→4 (children ordered as split_1to4's) and queues every leaf whose closure
    // condition this can have changed: the leaf across an edge split now; a corner child on
    // an edge that was split before (its halves may be split too: the other children's edges
    // are new, so whole); the coarser leaf on an edge of which an edge of t is half.
    void split(int t) {
        const auto v = tris_[t].v;
        const int level = tris_[t].level + 1;
        const std::uint8_t hint = tris_[t].hint;
        int known[3], across[3];
        detach(t, known, across);
        tris_[t].leaf = false;
        const int m[3] = {midpoint(v[0], v[1], known[0]), midpoint(v[1], v[2], known[1]),
                          midpoint(v[2], v[0], known[2])};
        leaves_ += 3;
        if (leaves_ > opts_.max_faces) over_budget(leaves_);
        const int c0 = static_cast<int>(tris_.size());
        tris_.push_back({{v[0], m[0], m[2]}, level, true, false, hint});
        tris_.push_back({{v[1], m[1], m[0]}, level, true, false, hint});
        tris_.push_back({{v[2], m[2], m[1]}, level, true, false, hint});
        tris_.push_back({{m[0], m[1], m[2]}, level, true, false, hint});
        for (int k = 0; k < 3; ++k) {
            const int j = (k + 2) % 3;  // corner k's child has halves of edges k and k + 2
            tris_[c0 + k].mid[0] = attach_edge(c0 + k, v[k], m[k]);
            tris_[c0 + k].mid[2] = attach_edge(c0 + k, m[j], v[k]);
            // The edge between two new midpoints is new: the corner child and the centre.
            edges_.try_emplace(edge_key(m[k], m[j]), EdgeSlot{-1, {c0 + k, c0 + 3}});
            if (known[k] >= 0 || known[j] >= 0) work_.push_back(c0 + k);
        }
        for (int k = 0; k < 3; ++k) {
            const int a = v[k], b = v[(k + 1) % 3];
            // The leaf across now has a split edge (across an edge split before, there is none:
            // the leaf that split it is no leaf).
            if (known[k] < 0 && across[k] >= 0) {
                AdaptiveTri& other = tris_[across[k]];
                for (int q = 0; q < 3; ++q)
                    if (edge_key(other.v[q], other.v[(q + 1) % 3]) == edge_key(a, b))
                        other.mid[q] = m[k];
                work_.push_back(across[k]);
            }
            // {a, b} may be half of a coarser edge {p, q} (a or b its midpoint): the face on
            // {p, q} now has an edge split twice.
            for (const int end : {a, b}) {
                const auto [p, q] = parent_[end];
                const int other = end == a ? b : a;
                if (p == other || q == other) push_leaves_on(p, q);
            }
        }
    }

    // Splits queued leaves that have two or three split edges or an edge split twice.
    void close() {
        while (!work_.empty()) {
            const int t = work_.back();
            work_.pop_back();
            if (!tris_[t].leaf) continue;
            int split_edges = 0;
            bool twice = false;
            for (int k = 0; k < 3; ++k) {
                const int a = tris_[t].v[k], b = tris_[t].v[(k + 1) % 3];
                const int mid = tris_[t].mid[k];
                if (mid < 0) continue;
                ++split_edges;
                if (mid_of(a, mid) >= 0 || mid_of(mid, b) >= 0) twice = true;
            }
            if (split_edges >= 2 || twice) {
                ++stats_.forced;
                split(t);
            }
        }
    }

    const Rule& rule_;
    const Select& select_;
    const Project& project_;
    const AdaptiveOptions& opts_;
    const char* who_;
    AdaptivePoints<Mesh> points_;
    std::vector<std::array<int, 2>> parent_;  // per vertex: the edge it splits, or {−1, −1}
    std::vector<AdaptiveTri> tris_;           // every face made; leaves are the current mesh
    EdgeMap<EdgeSlot> edges_;                 // edge → its new vertex and the leaves on it
    std::vector<int> work_;
    std::uint64_t leaves_ = 0;
    AdaptiveStats stats_;
};

}  // namespace subdivkit::subdiv::detail

namespace subdivkit::subdiv {

template <core::OpenMeshMesh Mesh, EdgeRule Rule, FaceSelector Select, Projector Project>
AdaptiveStats adaptive_1to4(Mesh& mesh, const Rule& rule, const Select& select,
                            const Project& project, const AdaptiveOptions& opts) {
    const char* who = opts.name ? opts.name : "adaptive_1to4";
    detail::RedGreen<Mesh, Rule, Select, Project> refinement(mesh, rule, select, project, opts,
                                                             who);
    return refinement.run(mesh);
}

template <core::OpenMeshMesh Mesh, EdgeRule Rule, FaceSelector Select, Projector Project>
AdaptiveStats adaptive_1to4(AdaptiveArrays& arrays, const Rule& rule, const Select& select,
                            const Project& project, const AdaptiveOptions& opts) {
    const char* who = opts.name ? opts.name : "adaptive_1to4";
    detail::RedGreen<Mesh, Rule, Select, Project> refinement(arrays, rule, select, project, opts,
                                                             who);
    return refinement.run(arrays);
}

template <core::OpenMeshMesh Mesh, FaceRule Rule, FaceSelector Select, Projector Project>
AdaptiveStats adaptive_1to3(Mesh& mesh, const Rule& rule, const Select& select,
                            const Project& project, const AdaptiveOptions& opts) {
    const char* who = opts.name ? opts.name : "adaptive_1to3";
    detail::AdaptivePoints<Mesh> points{{}, who};
    std::vector<detail::AdaptiveTri> tris;
    detail::read_adaptive_input(mesh, opts, who, points, tris);
    AdaptiveStats stats;
    std::uint64_t leaves = tris.size();
    for (int level = 0; level < opts.max_level; ++level) {
        const int n = static_cast<int>(tris.size());
        for (int t = 0; t < n; ++t) {
            if (!tris[t].leaf || tris[t].level != level) continue;
            const auto v = tris[t].v;
            const auto &a = points.p[v[0]], &b = points.p[v[1]], &c = points.p[v[2]];
            if (!select(CandidateFace{{a, b, c}, level, v})) continue;
            ++stats.selected;
            leaves += 2;
            if (leaves > opts.max_faces)
                core::fail<core::InvalidInput>(who, ": the refinement needs more than ", leaves,
                                               " faces, over the budget of ", opts.max_faces);
            const int centre = points.add(project(rule(a, b, c)));
            tris[t].leaf = false;
            for (int k = 0; k < 3; ++k) tris.push_back({{v[k], v[(k + 1) % 3], centre}, level + 1});
        }
    }
    std::vector<std::array<int, 3>> out;
    out.reserve(leaves);
    for (const auto& tri : tris)
        if (tri.leaf) {
            out.push_back(tri.v);
            if (tri.level > stats.deepest) stats.deepest = tri.level;
        }
    detail::write_adaptive_output(mesh, points, out, who);
    return stats;
}

}  // namespace subdivkit::subdiv
