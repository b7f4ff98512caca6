#include "subdivkit/shapes/solids.h"

#include "subdivkit/core/error.h"

#include <cmath>

namespace subdivkit::shapes {

namespace {

// Orients each triangle counter-clockwise seen from outside: for a convex solid around the
// origin, the face normal must point the same way as the face's centroid.
SolidData oriented(std::vector<OpenMesh::Vec3d> v, std::vector<std::array<int, 3>> t) {
    for (auto& tri : t) {
        const auto n = OpenMesh::cross(v[tri[1]] - v[tri[0]], v[tri[2]] - v[tri[0]]);
        if (OpenMesh::dot(n, v[tri[0]] + v[tri[1]] + v[tri[2]]) < 0) std::swap(tri[1], tri[2]);
    }
    return {std::move(v), std::move(t)};
}

}  // namespace

std::string_view to_string(Base base) {
    switch (base) {
        case Base::tetrahedron: return "tetrahedron";
        case Base::octahedron: return "octahedron";
        case Base::icosahedron: return "icosahedron";
    }
    return "?";
}

Base parse_base(std::string_view name) {
    for (Base b : {Base::tetrahedron, Base::octahedron, Base::icosahedron})
        if (name == to_string(b)) return b;
    core::fail<core::InvalidInput>("unknown base '", name,
                                   "' (expected tetrahedron, octahedron or icosahedron)");
}

const SolidData& tetrahedron_data() {
    static const SolidData data = [] {
        const double s2 = std::sqrt(2.0), s6 = std::sqrt(6.0);
        std::vector<OpenMesh::Vec3d> v = {{0.0, 0.0, -1.0},
                                          {0.0, 2.0 * s2 / 3.0, 1.0 / 3.0},
                                          {-s6 / 3.0, -s2 / 3.0, 1.0 / 3.0},
                                          {s6 / 3.0, -s2 / 3.0, 1.0 / 3.0}};
        // The lecture's faces a,b,c  d,c,b  a,d,b  a,c,d reversed to face outwards.
        return SolidData{std::move(v), {{0, 2, 1}, {3, 1, 2}, {0, 1, 3}, {0, 3, 2}}};
    }();
    return data;
}

const SolidData& octahedron_data() {
    static const SolidData data = oriented(
        {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}},
        {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}});
    return data;
}

const SolidData& icosahedron_data() {
    static const SolidData data = [] {
        const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
        const double len = std::sqrt(1.0 + phi * phi);
        const double a = 1.0 / len, b = phi / len;
        std::vector<OpenMesh::Vec3d> v = {{-a, b, 0}, {a, b, 0}, {-a, -b, 0}, {a, -b, 0},
                                          {0, -a, b}, {0, a, b}, {0, -a, -b}, {0, a, -b},
                                          {b, 0, -a}, {b, 0, a}, {-b, 0, -a}, {-b, 0, a}};
        std::vector<std::array<int, 3>> t = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10},
                                             {0, 10, 11}, {1, 5, 9},  {5, 11, 4}, {11, 10, 2},
                                             {10, 7, 6},  {7, 1, 8},  {3, 9, 4},  {3, 4, 2},
                                             {3, 2, 6},   {3, 6, 8},  {3, 8, 9},  {4, 9, 5},
                                             {2, 4, 11},  {6, 2, 10}, {8, 6, 7},  {9, 8, 1}};
        return oriented(std::move(v), std::move(t));
    }();
    return data;
}

const SolidData& solid_data(Base base) {
    switch (base) {
        case Base::tetrahedron: return tetrahedron_data();
        case Base::octahedron: return octahedron_data();
        case Base::icosahedron: return icosahedron_data();
    }
    core::fail<core::InvalidInput>("solid_data: unknown base");
}

}  // namespace subdivkit::shapes
