// The sphere pipeline: one request, planned once, built on the direct or the generic path.
// References: the generic operators called by hand (subdivide, normals, buffers), the
// closed-form counts, the error table, and a child process with a small address-space limit
// for the memory budget.

#include "subdivkit/sphere/pipeline.h"

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/normals/face_average.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/sphere/direct.h"
#include "subdivkit/subdiv/subdivide.h"
#include "support/agreement.h"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

using namespace subdivkit;
using shapes::Base;
using sphere::Normals;
using subdiv::Scheme;

namespace {

template <class T>
bool bits_equal(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool same_buffers(const core::MeshBuffers& a, const core::MeshBuffers& b) {
    return bits_equal(a.positions, b.positions) && bits_equal(a.normals, b.normals) &&
           bits_equal(a.indices, b.indices);
}

/// The generic pipeline written out by hand from the operators (what the CLI did before the
/// pipeline existed): base scaled to the radius, subdivide with projection, normals, buffers.
core::MeshBuffers by_hand(Scheme scheme, Base base, int level, Normals n, double radius) {
    auto mesh = shapes::make_solid(base);
    for (auto v : mesh.vertices()) mesh.set_point(v, mesh.point(v) * radius);
    const subdiv::SphereProjection project(core::Sphere{{0, 0, 0}, radius});
    subdiv::subdivide(mesh, scheme, level, project);
    switch (n) {
        case Normals::none: return core::to_indexed_buffers(mesh);
        case Normals::flat: return core::to_unwelded_buffers(mesh, normals::face_normals(mesh));
        case Normals::analytic:
            return core::to_indexed_buffers(mesh, normals::analytic_normals(mesh, project));
        case Normals::uniform:
            return core::to_indexed_buffers(
                mesh, normals::vertex_normals(mesh, normals::Weighting::uniform));
        case Normals::area:
            return core::to_indexed_buffers(
                mesh, normals::vertex_normals(mesh, normals::Weighting::area));
        case Normals::angle:
            return core::to_indexed_buffers(
                mesh, normals::vertex_normals(mesh, normals::Weighting::angle));
        case Normals::max:
            return core::to_indexed_buffers(mesh,
                                            normals::vertex_normals(mesh, normals::Weighting::max));
    }
    return {};
}

}  // namespace

TEST(SpherePipeline, NormalsNamesRoundTripAndUnknownNamesListTheValidOnes) {
    for (Normals n : {Normals::analytic, Normals::uniform, Normals::area, Normals::angle,
                      Normals::max, Normals::flat, Normals::none})
        EXPECT_EQ(sphere::parse_normals(sphere::to_string(n)), n);
    try {
        sphere::parse_normals("smooth");
        FAIL() << "no exception";
    } catch (const core::InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("'smooth' (expected analytic, uniform, area, angle, "
                                             "max, flat, none)"),
                  std::string::npos)
            << e.what();
    }
}

TEST(SpherePipeline, PicksTheDirectPathForMidpointWithAnyNormalsButFlat) {
    const auto path = [](Scheme s, Normals n, bool force) {
        return sphere::plan({.scheme = s, .level = 2, .normals = n, .force_generic = force}).path;
    };
    EXPECT_EQ(path(Scheme::midpoint, Normals::analytic, false), sphere::Path::direct);
    EXPECT_EQ(path(Scheme::midpoint, Normals::none, false), sphere::Path::direct);
    EXPECT_EQ(path(Scheme::midpoint, Normals::analytic, true), sphere::Path::generic);
    for (Normals n : {Normals::uniform, Normals::area, Normals::angle, Normals::max}) {
        EXPECT_EQ(path(Scheme::midpoint, n, false), sphere::Path::direct);
        EXPECT_EQ(path(Scheme::midpoint, n, true), sphere::Path::generic);
        EXPECT_EQ(path(Scheme::incenter, n, false), sphere::Path::generic);
    }
    EXPECT_EQ(path(Scheme::midpoint, Normals::flat, false), sphere::Path::generic);
    EXPECT_EQ(path(Scheme::centroid, Normals::analytic, false), sphere::Path::generic);
}

// The agreement the two paths owe each other (support/agreement.h: the same triangles and
// positions bit for bit, normals within 1 float ulp; face averages bit for bit), for every
// base, level, radius and normals the direct path takes (a request differs only in
// force_generic).
TEST(SpherePipeline, DirectAndGenericPathsAgree) {
    for (Base base : {Base::tetrahedron, Base::octahedron, Base::icosahedron})
        for (int level : {0, 1, 3, 5})
            for (Normals n : {Normals::analytic, Normals::none, Normals::uniform, Normals::area,
                              Normals::angle, Normals::max})
                for (double radius : {1.0, 2.5, 1e-3}) {
                    SCOPED_TRACE(testing::Message()
                                 << shapes::to_string(base) << " level " << level << " "
                                 << sphere::to_string(n) << " r " << radius);
                    sphere::Request r{.base = base, .level = level, .normals = n, .radius = radius};
                    const auto direct = sphere::run(r);
                    r.force_generic = true;
                    const auto generic = sphere::run(r);
                    ASSERT_EQ(direct.plan.path, sphere::Path::direct);
                    ASSERT_EQ(generic.plan.path, sphere::Path::generic);
                    const auto agree = test::agreement(direct.buffers, generic.buffers);
                    EXPECT_TRUE(agree.ok()) << agree.max_normal_ulps << " ulp";
                    // Face averages come from the same double points by the same
                    // arithmetic: bit for bit.
                    if (n != Normals::analytic) {
                        EXPECT_EQ(agree.normals_differing, 0u);
                    }
                }
}

TEST(SpherePipeline, GenericPathIsTheOperatorsCalledByHand) {
    struct Case {
        Scheme scheme;
        Base base;
        int level;
        Normals normals;
        double radius;
    };
    for (const Case& c : {Case{Scheme::centroid, Base::octahedron, 2, Normals::max, 2.0},
                          Case{Scheme::incenter, Base::icosahedron, 2, Normals::angle, 0.5},
                          Case{Scheme::midpoint, Base::icosahedron, 1, Normals::flat, 3.0},
                          Case{Scheme::incenter, Base::tetrahedron, 3, Normals::uniform, 1.0},
                          Case{Scheme::midpoint, Base::tetrahedron, 3, Normals::area, 1.0},
                          Case{Scheme::centroid, Base::tetrahedron, 3, Normals::analytic, 7.0},
                          Case{Scheme::midpoint, Base::octahedron, 4, Normals::analytic, 1.0}}) {
        SCOPED_TRACE(testing::Message()
                     << subdiv::to_string(c.scheme) << " " << sphere::to_string(c.normals));
        const auto got = sphere::run({.scheme = c.scheme,
                                      .base = c.base,
                                      .level = c.level,
                                      .normals = c.normals,
                                      .radius = c.radius});
        EXPECT_TRUE(same_buffers(got.buffers,
                                 by_hand(c.scheme, c.base, c.level, c.normals, c.radius)));
        const auto counts = subdiv::refined_counts(c.scheme,
                                                   {shapes::solid_data(c.base).vertices.size(), 0,
                                                    shapes::solid_data(c.base).triangles.size()},
                                                   c.level);
        EXPECT_EQ(got.buffers.triangle_count(), counts.faces);
    }
}

TEST(SpherePipeline, DefaultsAreTheCommandLinesAndTargetsChooseFromTheTable) {
    const auto p = sphere::plan({});
    EXPECT_EQ(p.scheme, Scheme::midpoint);
    EXPECT_EQ(p.base, Base::tetrahedron);
    EXPECT_EQ(p.level, 5);
    EXPECT_FALSE(p.target);
    // The README's target table: 1080 pixels → icosahedron level 5 (20,480 faces).
    const auto t = sphere::plan({.pixels = 1080.0});
    ASSERT_TRUE(t.target);
    EXPECT_EQ(t.base, Base::icosahedron);
    EXPECT_EQ(t.level, 5);
    EXPECT_EQ(t.counts.faces, 20480u);
    EXPECT_LT(t.target->error.radial * 1080 / 2, 0.5);
    // A base given with a target restricts the choice; max_error is in model units.
    const auto o = sphere::plan({.base = Base::octahedron, .max_error = 1e-3, .radius = 10.0});
    EXPECT_EQ(o.base, Base::octahedron);
    EXPECT_LT(sphere::level_error(o.scheme, o.base, o.level).radial * 10.0, 1e-3);
    EXPECT_GE(sphere::level_error(o.scheme, o.base, o.level - 1).radial * 10.0, 1e-3);
}

TEST(SpherePipeline, UniformForPixelsIsTheDirectMidpointSphereThePixelsTargetPicks) {
    // 1080 pixels: icosahedron level 5, as above; 100 pixels: fewer faces, still within
    // half a pixel, and level − 1 would not be.
    for (const double pixels : {1080.0, 100.0}) {
        const auto p = sphere::plan({.scheme = Scheme::midpoint, .pixels = pixels});
        ASSERT_EQ(p.path, sphere::Path::direct);
        EXPECT_LT(sphere::level_error(p.scheme, p.base, p.level).radial * pixels / 2, 0.5);
        EXPECT_GE(sphere::level_error(p.scheme, p.base, p.level - 1).radial * pixels / 2, 0.5);
        const auto got = sphere::uniform_for_pixels(pixels);
        const auto want = sphere::direct_sphere({.base = p.base, .level = p.level});
        EXPECT_EQ(got.indices, want.indices) << pixels;
        EXPECT_EQ(got.positions, want.positions) << pixels;
        EXPECT_EQ(got.normals, want.normals) << pixels;
    }
    EXPECT_THROW(sphere::uniform_for_pixels(0.0), core::InvalidInput);
}

TEST(SpherePipeline, BadRequestsAreRejectedWithTheirReason) {
    const auto message = [](const sphere::Request& r) -> std::string {
        try {
            sphere::plan(r);
        } catch (const core::InvalidInput& e) {
            return e.what();
        }
        return "no exception";
    };
    EXPECT_NE(message({.level = -1}).find("level -1 is negative"), std::string::npos);
    EXPECT_NE(message({.radius = 0.0}).find("radius 0 is not a positive"), std::string::npos);
    EXPECT_NE(message({.threads = 0}).find("threads 0"), std::string::npos);
    EXPECT_NE(message({.level = 3, .pixels = 100.0}).find("cannot be combined"), std::string::npos);
    EXPECT_NE(message({.max_error = -1.0}).find("max error -1"), std::string::npos);
    EXPECT_NE(message({.scheme = Scheme::centroid, .max_error = 1e-3}).find("no sphere"),
              std::string::npos);
    // Limits, from the closed-form counts: uint32 indices on the direct path, OpenMesh's int
    // handles on the generic one.
    EXPECT_NE(message({.level = 16}).find("uint32"), std::string::npos);
    EXPECT_NE(message({.level = 15, .force_generic = true}).find("int handles"), std::string::npos);
    EXPECT_NE(message({.scheme = Scheme::centroid, .level = 20}).find("int handles"),
              std::string::npos);
}

// The budget is checked before anything is allocated: under a 256 MiB address-space limit, a
// level-12 request (≈ 1.6 GB) fails with the budget's message and level 3 still builds. Run in
// a child process, so the limit does not reach the test runner.
// ASan reserves terabytes of address space for its shadow before main(), so an RLIMIT_AS of
// 256 MiB starves even the small control; this test runs in the uninstrumented builds only.
#ifndef __SANITIZE_ADDRESS__
TEST(SpherePipeline, MemoryBudgetIsCheckedBeforeAllocating) {
    const auto child = [](int level, bool generic) {
        const pid_t pid = fork();
        if (pid == 0) {
            const rlim_t limit = rlim_t{256} << 20;
            rlimit lim{limit, limit};
            setrlimit(RLIMIT_AS, &lim);
            try {
                const auto r = sphere::run({.level = level, .force_generic = generic});
                _exit(r.buffers.triangle_count() == (4u << (2 * level)) ? 0 : 3);
            } catch (const core::InvalidInput& e) {
                _exit(std::strstr(e.what(), "MiB are available") ? 10 : 4);
            } catch (...) {
                _exit(5);  // e.g. std::bad_alloc: the budget was not checked first
            }
        }
        int status = 0;
        waitpid(pid, &status, 0);
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    };
    EXPECT_EQ(child(12, false), 10);
    EXPECT_EQ(child(12, true), 10);
    EXPECT_EQ(child(3, false), 0);  // negative control: the limit itself lets small spheres through
    EXPECT_EQ(child(3, true), 0);
}
#endif

// Progress: both paths report "faces made" up to the closed-form total (every level's output
// faces), ending with done == total, and reporting changes nothing in the buffers (the direct
// path cuts its last level into chunks for the reports; level 9 from the tetrahedron gives
// 4 chunks, on one thread and on two).
TEST(SpherePipeline, ProgressCountsTheFacesMadeAndChangesNothing) {
    struct Case {
        Scheme scheme;
        Normals normals;
        int level, threads;
    };
    for (const Case c : {Case{Scheme::midpoint, Normals::analytic, 9, 1},
                         Case{Scheme::midpoint, Normals::analytic, 9, 2},
                         Case{Scheme::midpoint, Normals::area, 4, 1},
                         Case{Scheme::centroid, Normals::analytic, 4, 1}}) {
        SCOPED_TRACE(testing::Message() << subdiv::to_string(c.scheme) << " level " << c.level
                                        << " threads " << c.threads);
        sphere::Request r;
        r.scheme = c.scheme;
        r.level = c.level;
        r.normals = c.normals;
        r.threads = c.threads;
        const auto plan = sphere::plan(r);
        std::uint64_t want = 0;
        const auto& solid = shapes::solid_data(plan.base);
        for (int level = 1; level <= c.level; ++level)
            want += subdiv::refined_counts(c.scheme,
                                           {solid.vertices.size(),
                                            solid.vertices.size() + solid.triangles.size() - 2,
                                            solid.triangles.size()},
                                           level)
                        .faces;
        std::vector<std::uint64_t> done;
        std::uint64_t total = 0;
        const auto with =
            sphere::build(plan, [&](std::string_view stage, std::uint64_t d, std::uint64_t t) {
                EXPECT_EQ(stage, "faces made");
                done.push_back(d);
                total = t;
            });
        EXPECT_EQ(total, want);
        ASSERT_GE(done.size(), 2u);
        EXPECT_EQ(done.front(), 0u);
        EXPECT_EQ(done.back(), want);
        EXPECT_TRUE(std::is_sorted(done.begin(), done.end()));
        if (c.level == 9 && c.threads == 1) {
            EXPECT_EQ(done.size(), 1u + 8u + 4u);  // 0, 8 levels, 4 chunks
        }
        EXPECT_TRUE(same_buffers(with.buffers, sphere::build(plan).buffers));
    }
}
