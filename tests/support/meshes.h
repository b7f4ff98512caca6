#pragma once
// Small hand-made meshes shared by the tests.

#include "subdivkit/core/mesh.h"

#include <cmath>
#include <limits>
#include <vector>

namespace subdivkit::test {

/// One triangle A=(0,0,0), B=(4,0,0), C=(0,3,0): sides |BC| = 5, |CA| = 3, |AB| = 4.
template <class Mesh>
Mesh right_triangle() {
    using P = typename Mesh::Point;
    Mesh m;
    auto a = m.add_vertex(P(0, 0, 0)), b = m.add_vertex(P(4, 0, 0)), c = m.add_vertex(P(0, 3, 0));
    m.add_face(a, b, c);
    return m;
}

/// One quad, the unit square in the z = 0 plane, as a double PolyMesh: the input every
/// triangles-only operator must refuse.
inline OpenMesh::PolyMesh_ArrayKernelT<core::DoubleTraits> unit_quad() {
    OpenMesh::PolyMesh_ArrayKernelT<core::DoubleTraits> m;
    using P = core::TriMesh::Point;
    auto a = m.add_vertex(P(0, 0, 0)), b = m.add_vertex(P(1, 0, 0));
    auto c = m.add_vertex(P(1, 1, 0)), d = m.add_vertex(P(0, 1, 0));
    m.add_face(std::vector{a, b, c, d});
    return m;
}

/// The cube [−1, 1]³, each face split into two triangles, counter-clockwise from outside.
template <class Mesh>
Mesh triangulated_cube() {
    using P = typename Mesh::Point;
    Mesh m;
    typename Mesh::VertexHandle v[8];
    for (int i = 0; i < 8; ++i)
        v[i] = m.add_vertex(P(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
        m.add_face(v[q[0]], v[q[1]], v[q[2]]);
        m.add_face(v[q[0]], v[q[2]], v[q[3]]);
    }
    return m;
}

/// An open patch: a 3×3 grid of unit squares in the z = 0 plane, two triangles each.
template <class Mesh>
Mesh grid_patch(int n = 3) {
    using P = typename Mesh::Point;
    Mesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) m.add_vertex(P(i, j, 0));
    auto at = [n](int i, int j) { return typename Mesh::VertexHandle(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            m.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1));
            m.add_face(at(i, j), at(i + 1, j + 1), at(i, j + 1));
        }
    return m;
}

/// Units in the last place of `x` for scalar type S.
template <class S>
double ulp_of(double x) {
    const S s = static_cast<S>(x);
    return static_cast<double>(std::nextafter(s, std::numeric_limits<S>::infinity()) - s);
}

}  // namespace subdivkit::test
