// The sampled two-sided Hausdorff distance of metrics::hausdorff_to_sphere against an
// independent computation: CGAL Polygon Mesh Processing's approximate_Hausdorff_distance, each
// way, between the mesh and a fine sphere mesh (icosahedron, 5 midpoint levels projected:
// 20480 faces, itself within 2.85e-4 of the sphere; level 6 cost twice the time under ASan,
// and the tolerance below is set by CGAL's sampling, not by the fine mesh).

#include "subdivkit/metrics/sphere_error.h"

#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"
#include "support/meshes.h"

#include <gtest/gtest.h>

#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <string>
#include <vector>

using namespace subdivkit;

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

SurfaceMesh to_cgal(const core::TriMesh& mesh) {
    SurfaceMesh sm;
    std::vector<SurfaceMesh::Vertex_index> vi;
    for (auto v : mesh.vertices()) {
        const auto& p = mesh.point(v);
        vi.push_back(sm.add_vertex(Kernel::Point_3(p[0], p[1], p[2])));
    }
    for (auto f : mesh.faces()) {
        std::vector<SurfaceMesh::Vertex_index> c;
        for (auto v : mesh.fv_range(f)) c.push_back(vi[v.idx()]);
        sm.add_face(c[0], c[1], c[2]);
    }
    return sm;
}

const SurfaceMesh& fine_sphere() {
    static const SurfaceMesh sm = [] {
        auto m = shapes::icosahedron();
        subdiv::subdivide(m, subdiv::Scheme::midpoint, 5, subdiv::SphereProjection());
        return to_cgal(m);
    }();
    return sm;
}

double cgal_two_sided(const core::TriMesh& mesh) {
    const SurfaceMesh sm = to_cgal(mesh);
    // A fixed seed: CGAL's default Random is seeded from the clock, and its samples moved the
    // result by up to 1.4e-3 from run to run.
    const auto np = PMP::parameters::number_of_points_per_area_unit(3000).random_seed(1);
    const double a = PMP::approximate_Hausdorff_distance<CGAL::Sequential_tag>(sm, fine_sphere(),
                                                                               np);
    const double b = PMP::approximate_Hausdorff_distance<CGAL::Sequential_tag>(fine_sphere(), sm,
                                                                               np);
    return std::max(a, b);
}

}  // namespace

// The base solids and two refined spheres, one test each (together 21 s under ASan), so that
// ctest -j spreads them.
struct MeshCase {
    const char* name;
    shapes::Base base;
    subdiv::Scheme scheme;
    int level;
};

class HausdorffAgainstCgalMesh : public testing::TestWithParam<MeshCase> {};

TEST_P(HausdorffAgainstCgalMesh, AgreesOnTheSphere) {
    const MeshCase& c = GetParam();
    auto mesh = shapes::make_solid(c.base);
    subdiv::subdivide(mesh, c.scheme, c.level, subdiv::SphereProjection());
    const auto tris = metrics::triangles_of(mesh);
    const double ours = metrics::hausdorff_to_sphere(tris, core::unit_sphere()).distance();
    // CGAL samples both surfaces (a lower bound each way) and measures to the fine mesh,
    // which lies up to 2.85e-4 inside the sphere. The rest is sampling: with clock-seeded
    // samples the difference reached 1.4e-3 (the 1→3 mesh); the tolerance is twice that.
    const double cgal = cgal_two_sided(mesh);
    EXPECT_NEAR(ours, cgal, 3e-3);
    EXPECT_GT(cgal, 0.5 * ours);  // not vacuous: both measure something
}

INSTANTIATE_TEST_SUITE_P(
    BaseSolidsAndRefinedSpheres, HausdorffAgainstCgalMesh,
    testing::Values(
        MeshCase{"tetrahedron", shapes::Base::tetrahedron, subdiv::Scheme::midpoint, 0},
        MeshCase{"octahedron", shapes::Base::octahedron, subdiv::Scheme::midpoint, 0},
        MeshCase{"icosahedron", shapes::Base::icosahedron, subdiv::Scheme::midpoint, 0},
        MeshCase{"tetrahedron_incenter_3", shapes::Base::tetrahedron, subdiv::Scheme::incenter, 3},
        MeshCase{"octahedron_midpoint_2", shapes::Base::octahedron, subdiv::Scheme::midpoint, 2}),
    [](const testing::TestParamInfo<MeshCase>& p) { return std::string(p.param.name); });

// A mesh that is not a sphere output: the cube [−0.8, 0.8]³ crosses the unit sphere (its
// corners are 1.386 out, its face centres 0.2 in), so both sides of the distance matter.
TEST(HausdorffAgainstCgal, CubeThatCrossesTheSphere) {
    auto cube = test::triangulated_cube<core::TriMesh>();
    for (auto v : cube.vertices()) cube.set_point(v, 0.8 * cube.point(v));
    const auto tris = metrics::triangles_of(cube);
    const auto h = metrics::hausdorff_to_sphere(tris, core::unit_sphere());
    EXPECT_NEAR(h.mesh_to_sphere, 0.8 * std::sqrt(3.0) - 1.0, 1e-15);
    EXPECT_NEAR(h.distance(), cgal_two_sided(cube), 3e-3);
}
