#include "subdivkit/compare/schemes.h"

#include "subdivkit/core/error.h"
#include "subdivkit/core/topology.h"
#include "subdivkit/metrics/sphere_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace subdivkit;

namespace {

const compare::SchemeInfo& scheme(const char* name) { return compare::find_scheme(name); }

metrics::SphereError error_of(const char* name, shapes::Base base, int level) {
    const auto mesh = compare::refine(scheme(name), base, level);
    return metrics::sphere_error(mesh, core::unit_sphere(),
                                 {.quadrature_splits = 2, .hausdorff_samples = 256});
}

}  // namespace

class EveryScheme : public ::testing::TestWithParam<std::string> {};

INSTANTIATE_TEST_SUITE_P(Registry, EveryScheme,
                         ::testing::Values("midpoint", "centroid", "incenter", "sqrt3", "osd-loop",
                                           "cgal-loop", "cgal-sqrt3", "om-loop", "om-sqrt3",
                                           "om-butterfly"),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                             std::string n = param.param;
                             for (char& c : n)
                                 if (c == '-') c = '_';
                             return n;
                         });

// Two steps on the tetrahedron: 4·k² faces, a closed oriented manifold of genus 0 with every
// vertex on the sphere, whoever's code refined it.
TEST_P(EveryScheme, TwoStepsGiveAClosedSphereOnTheSphere) {
    const auto& s = scheme(GetParam().c_str());
    const auto mesh = compare::refine(s, shapes::Base::tetrahedron, 2);
    EXPECT_EQ(mesh.n_faces(), 4u * s.face_factor * s.face_factor);
    EXPECT_EQ(compare::refined_faces(s, 4, 2), mesh.n_faces());
    EXPECT_TRUE(core::is_closed_manifold(mesh));
    EXPECT_EQ(core::euler_characteristic(mesh), 2);
    EXPECT_GT(core::signed_volume(mesh), 0.0);
    for (auto v : mesh.vertices()) EXPECT_NEAR(mesh.point(v).norm(), 1.0, 1e-14) << v.idx();
}

// Loop's scheme from three libraries, each step followed by the same projection: the same
// surfaces. OpenSubdiv's stencil weights are float, so agreement is to about 1e-7.
TEST(ReferenceSchemes, ThreeLoopImplementationsAgree) {
    for (auto base : {shapes::Base::tetrahedron, shapes::Base::icosahedron}) {
        const auto om = error_of("om-loop", base, 3);
        for (const char* other : {"cgal-loop", "osd-loop"}) {
            const auto e = error_of(other, base, 3);
            EXPECT_NEAR(e.max_deviation, om.max_deviation, 1e-6) << other;
            EXPECT_NEAR(e.surface.rms, om.surface.rms, 1e-6) << other;
            EXPECT_NEAR(e.area_volume.volume_error, om.area_volume.volume_error, 1e-6) << other;
        }
    }
}

TEST(ReferenceSchemes, TwoSqrt3ImplementationsAgree) {
    const auto om = error_of("om-sqrt3", shapes::Base::octahedron, 3);
    const auto cgal = error_of("cgal-sqrt3", shapes::Base::octahedron, 3);
    EXPECT_NEAR(cgal.max_deviation, om.max_deviation, 1e-12);
    EXPECT_NEAR(cgal.area_volume.area_error, om.area_volume.area_error, 1e-12);
}

// The 1→4 split halves every edge, so the chord sagitta falls as h²: ×1/4 per level.
TEST(Convergence, MidpointErrorFallsFourfoldPerLevel) {
    double prev = error_of("midpoint", shapes::Base::icosahedron, 2).max_deviation;
    for (int level = 3; level <= 5; ++level) {
        const double e = error_of("midpoint", shapes::Base::icosahedron, level).max_deviation;
        EXPECT_NEAR(prev / e, 4.0, 0.25) << "level " << level;
        prev = e;
    }
}

// The 1→3 splits never split an old edge: the tetrahedron's six edges survive every level, and
// each edge's midpoint is 1/√3 from the centre (half-chord √(2/3) on the unit sphere). So the
// exact deviation stays ≥ 1 − 1/√3 forever: these schemes do not converge. Flipping the old
// edges (sqrt3) removes them, and the error falls.
TEST(Convergence, OneToThreeSplitsDoNotConvergeButSqrt3Does) {
    const double floor = 1.0 - 1.0 / std::sqrt(3.0);
    for (const char* name : {"centroid", "incenter"})
        for (int level = 0; level <= 5; ++level)
            EXPECT_GE(error_of(name, shapes::Base::tetrahedron, level).max_deviation, floor - 1e-15)
                << name << " level " << level;
    EXPECT_LT(error_of("sqrt3", shapes::Base::tetrahedron, 6).max_deviation, 0.1 * floor);
}

TEST(Registry, ParsesListsAndRejectsBadNames) {
    EXPECT_EQ(compare::parse_scheme_list("all").size(), compare::schemes().size());
    EXPECT_EQ(compare::parse_scheme_list("ours").size(), 4u);
    EXPECT_EQ(compare::parse_scheme_list("reference").size(), 6u);
    EXPECT_EQ(compare::parse_scheme_list("midpoint, om-loop")[1]->name, "om-loop");
    EXPECT_THROW(compare::parse_scheme_list("midpoint,nope"), core::InvalidInput);
    EXPECT_THROW(compare::parse_scheme_list("midpoint,midpoint"), core::InvalidInput);
    EXPECT_THROW(compare::parse_scheme_list(""), core::InvalidInput);
    EXPECT_EQ(compare::parse_base_list("all").size(), 3u);
    EXPECT_THROW(compare::parse_base_list("cube"), core::InvalidInput);
    const auto r = compare::parse_level_range("0-7");
    EXPECT_EQ(r.min, 0);
    EXPECT_EQ(r.max, 7);
    EXPECT_EQ(compare::parse_level_range("3").min, 3);
    for (const char* bad : {"", "-", "3-1", "a", "1-x", "-2", "0-99"})
        EXPECT_THROW(compare::parse_level_range(bad), core::InvalidInput) << bad;
}
