// Face-average normals on the direct path (sphere/direct_normals.h): the double points
// recomputed from the triangles are the generic path's bit for bit, and so are the normals.
// Reference: subdiv::subdivide with sphere projection, normals::vertex_normals on its mesh,
// core::to_indexed_buffers.

#include "subdivkit/sphere/direct_normals.h"

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/cpu.h"
#include "subdivkit/core/error.h"
#include "subdivkit/normals/face_average.h"
#include "subdivkit/sphere/base.h"
#include "subdivkit/sphere/direct.h"
#include "subdivkit/subdiv/subdivide.h"
#include "support/agreement.h"
#include "support/avx2_choice.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

using namespace subdivkit;
using normals::Weighting;
using shapes::Base;

namespace {

core::TriMesh generic_mesh(const sphere::DirectOptions& o) {
    auto m = sphere::base_mesh(o.base, o.sphere);
    subdiv::subdivide(m, subdiv::Scheme::midpoint, o.level, subdiv::SphereProjection(o.sphere));
    return m;
}

using NormalsAvx2Choice = test::ScopedAvx2<normals::detail::force_avx2>;

const core::Sphere kSpheres[] = {{{0, 0, 0}, 1.0}, {{1.0, -2.0, 0.5}, 2.5}, {{0, 0, 0}, 1e-3}};

}  // namespace

TEST(DirectPoints, AreTheGenericPathsPointsBitForBit) {
    for (Base base : {Base::tetrahedron, Base::octahedron, Base::icosahedron})
        for (int level : {0, 1, 2, 4, 6})
            for (const auto& s : kSpheres) {
                SCOPED_TRACE(testing::Message()
                             << shapes::to_string(base) << " level " << level << " r " << s.radius);
                const sphere::DirectOptions o{
                    .base = base, .level = level, .sphere = s, .normals = false};
                const auto out = sphere::direct_sphere(o);
                EXPECT_TRUE(test::same_bits(sphere::direct_points(o, out.indices),
                                            core::points_of(generic_mesh(o))));
            }
}

// Negative controls: triangles of another level are refused; the same faces with their
// corners rotated, or two parents' children swapped, are no longer the hierarchy the points
// are read from: refused, or other points.
TEST(DirectPoints, OtherTrianglesAreRefusedOrGiveOtherPoints) {
    const sphere::DirectOptions o{.base = Base::octahedron, .level = 4, .normals = false};
    const auto out = sphere::direct_sphere(o);
    const auto want = sphere::direct_points(o, out.indices);
    const auto other = sphere::direct_sphere({.base = Base::octahedron, .level = 3});
    EXPECT_THROW(sphere::direct_points(o, other.indices), core::InvalidInput);
    const auto refused_or_other = [&](const std::vector<std::uint32_t>& tri) {
        try {
            return !test::same_bits(sphere::direct_points(o, tri), want);
        } catch (const core::InvalidInput&) {
            return true;
        }
    };
    auto rotated = out.indices;
    for (std::size_t t = 0; t < rotated.size(); t += 3)
        std::rotate(rotated.begin() + std::ptrdiff_t(t), rotated.begin() + std::ptrdiff_t(t + 1),
                    rotated.begin() + std::ptrdiff_t(t + 3));
    EXPECT_TRUE(refused_or_other(rotated));
    auto swapped = out.indices;
    std::swap_ranges(swapped.begin(), swapped.begin() + 48, swapped.begin() + 48);
    EXPECT_TRUE(refused_or_other(swapped));
    auto wrong = out.indices;
    wrong[2] = static_cast<std::uint32_t>(want.size());  // not a vertex at all
    EXPECT_THROW(sphere::direct_points(o, wrong), core::InvalidInput);
    // The uniform last level reads each parent's children itself: a child that is not the
    // 1->4 layout, or the rotated triangles, are refused too.
    auto broken = out;
    broken.indices[12 * 7 + 1] = broken.indices[12 * 7 + 3];
    EXPECT_THROW(sphere::add_face_average_normals(o, Weighting::uniform, broken),
                 core::InvalidInput);
    auto turned = out;
    turned.indices = rotated;
    EXPECT_THROW(sphere::add_face_average_normals(o, Weighting::uniform, turned),
                 core::InvalidInput);
}

// Every weighting, on spheres off the origin too, with the uniform last level's AVX2 lanes
// and with its scalar loop: the generic path's float normals bit for bit. Control: another
// weighting's normals differ (the comparison sees the normals).
TEST(DirectFaceAverage, IsTheGenericPathsNormalsBitForBit) {
    std::vector<bool> widths{false};
    if (core::cpu_has_avx2()) widths.push_back(true);
    for (const bool avx2 : widths)
        for (Base base : {Base::tetrahedron, Base::icosahedron})
            for (int level : {0, 1, 3, 5})
                for (const auto& s : kSpheres)
                    for (auto w :
                         {Weighting::uniform, Weighting::area, Weighting::angle, Weighting::max}) {
                        SCOPED_TRACE(testing::Message()
                                     << shapes::to_string(base) << " level " << level << " r "
                                     << s.radius << " " << normals::to_string(w) << " avx2 "
                                     << avx2);
                        const NormalsAvx2Choice choice(avx2);
                        const sphere::DirectOptions o{
                            .base = base, .level = level, .sphere = s, .normals = false};
                        auto got = sphere::direct_sphere(o);
                        sphere::add_face_average_normals(o, w, got);
                        const auto mesh = generic_mesh(o);
                        const auto want =
                            core::to_indexed_buffers(mesh, normals::vertex_normals(mesh, w));
                        EXPECT_TRUE(test::same_bits(got.indices, want.indices));
                        EXPECT_TRUE(test::same_bits(got.positions, want.positions));
                        EXPECT_TRUE(test::same_bits(got.normals, want.normals));
                        if (level >= 3 && w != Weighting::uniform) {
                            auto uniform = sphere::direct_sphere(o);
                            sphere::add_face_average_normals(o, Weighting::uniform, uniform);
                            EXPECT_FALSE(test::same_bits(uniform.normals, got.normals));
                        }
                    }
}
