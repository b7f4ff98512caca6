#pragma once
// The numbering of a 1→4 split, in one place: subdiv::split_1to4 (split_impl.h) rebuilds an
// OpenMesh mesh with it, and sphere::direct_sphere replays it on flat arrays.
//
// Old edge e owns halfedges 2e and 2e + 1 (OpenMesh's ArrayKernel); halfedge h = 2e + s runs
// from a to b along edge e, s = 1 when against the edge's own direction. After the split:
// - edge e's midpoint is vertex V + e;
// - edge e is split into edges 2e and 2e + 1, and h into first_half(h): a → m and
//   second_half(h): m → b;
// - face f's three inner edges are 2E + 3f + k; the even halfedge of inner edge k runs
//   m_k → m_{k+2} (corner k's side), its odd one the other way (the centre's side);
// - face f's children are 4f + k (the corner at v_k) and 4f + 3 (the centre).

#include <concepts>

namespace subdivkit::subdiv::split_numbering {

template <std::integral I>
constexpr I midpoint(I n_vertices, I h) {
    return n_vertices + (h >> 1);
}

template <std::integral I>
constexpr I first_half(I h) {
    return 4 * (h >> 1) + ((h & 1) ? 3 : 0);
}

template <std::integral I>
constexpr I second_half(I h) {
    return 4 * (h >> 1) + ((h & 1) ? 1 : 2);
}

/// The even halfedge of face f's inner edge k (k = 0, 1, 2); its odd twin is one more.
template <std::integral I>
constexpr I inner_even(I n_edges, I f, int k) {
    return 2 * (2 * n_edges + 3 * f + static_cast<I>(k));
}

/// What face f's side k (old halfedge h_k from v_k to v_k+1) becomes.
template <std::integral I>
struct Side {
    I m;       ///< its midpoint
    I first;   ///< v_k → m
    I second;  ///< m → v_k+1
    I even;    ///< the even halfedge of inner edge k: m_k → m_{k+2}
};

template <std::integral I>
constexpr Side<I> side(I n_vertices, I n_edges, I f, int k, I h) {
    return {midpoint(n_vertices, h), first_half(h), second_half(h), inner_even(n_edges, f, k)};
}

}  // namespace subdivkit::subdiv::split_numbering
