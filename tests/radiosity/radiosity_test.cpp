// Radiosity against independent references:
//  - closed forms (Howell's catalogue of configuration factors): parallel, directly opposed
//    unit squares (C-11) and perpendicular unit squares sharing an edge (C-14), within the
//    discretisation error measured for the default ray count (README);
//  - reciprocity A_i F_ij = A_j F_ji and closure Σ_j F_ij = 1 in a closed room;
//  - the white furnace: a closed room where every patch emits e and reflects ρ has
//    B = e / (1 − ρ) everywhere;
//  - Part 2's invariant: one convex object gives the flat raster image's colours (ka = ks = 0);
//  - energy: emitted + direct = absorbed + escaped, to the tolerance;
//  - determinism over thread counts; bad input (kd > 1, the memory budget, no convergence).
// Each check has a negative control that makes the same comparison fail.

#include "subdivkit/radiosity/radiosity.h"

#include "subdivkit/assembly/assembly.h"
#include "subdivkit/core/error.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/render/scene_render.h"
#include "subdivkit/scene/scene.h"
#include "subdivkit/trace/whitted.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace subdivkit {
namespace {

using glm::dvec3;
constexpr double pi = std::numbers::pi;

/// Howell C-11: identical, parallel, directly opposed rectangles a × b at distance c.
double parallel_rectangles(double a, double b, double c) {
    const double x = a / c, y = b / c;
    const double x1 = std::sqrt(1 + x * x), y1 = std::sqrt(1 + y * y);
    return 2.0 / (pi * x * y) *
           (std::log(x1 * x1 * y1 * y1 / (1 + x * x + y * y)) / 2.0 + x * y1 * std::atan(x / y1) +
            y * x1 * std::atan(y / x1) - x * std::atan(x) - y * std::atan(y));
}

/// Howell C-14: from a rectangle w × l to a perpendicular h × l one sharing the edge l.
double perpendicular_rectangles(double w, double h, double l) {
    const double W = w / l, H = h / l, w2 = W * W, h2 = H * H, s = std::sqrt(w2 + h2);
    const double a = (1 + w2) * (1 + h2) / (1 + w2 + h2);
    const double b = std::pow(w2 * (1 + w2 + h2) / ((1 + w2) * (w2 + h2)), w2);
    const double c = std::pow(h2 * (1 + h2 + w2) / ((1 + h2) * (h2 + w2)), h2);
    return 1.0 / (pi * W) *
           (W * std::atan(1 / W) + H * std::atan(1 / H) - s * std::atan(1 / s) +
            0.25 * std::log(a * b * c));
}

/// Everything a form-factor check needs: the scene's patches, engine and form factors.
struct Cast {
    std::vector<assembly::Object> objects;
    std::vector<radiosity::Patch> patches;
    radiosity::FormFactors raw, f;
    radiosity::FormFactorStats stats;
};

Cast cast_scene(const std::string& json, int rays = 256) {
    Cast s;
    const auto scene = scene::parse_scene(json);
    s.objects = assembly::assemble(scene);
    s.patches = radiosity::make_patches(s.objects);
    std::vector<core::MeshBuffers> meshes;
    for (const auto& o : s.objects) meshes.push_back(o.mesh);
    const rays::Engine engine(meshes);
    s.raw = radiosity::cast_form_factors(engine, s.patches,
                                         {.rays = rays, .epsilon = 1e-5, .stats = &s.stats});
    s.f = radiosity::reciprocal_form_factors(s.raw, s.patches, &s.stats);
    return s;
}

/// F from object `from` to object `to`: Σ_{i∈from} A_i Σ_{j∈to} F_ij / Σ_{i∈from} A_i.
double object_factor(const Cast& s, const radiosity::FormFactors& f, std::uint32_t from,
                     std::uint32_t to) {
    double num = 0.0, area = 0.0;
    for (std::size_t i = 0; i < s.patches.size(); ++i) {
        if (s.patches[i].object != from) continue;
        area += s.patches[i].area;
        for (std::uint64_t k = f.rows[i]; k < f.rows[i + 1]; ++k)
            if (s.patches[f.columns[k]].object == to) num += s.patches[i].area * f.values[k];
    }
    return num / area;
}

// Two unit squares, the lower facing up at z = 0, the upper facing down at z = c.
std::string parallel_squares(double c, int n) {
    const std::string z = std::to_string(c), sub = std::to_string(n);
    return R"({"objects": [{"quad": [[0,0,0],[1,0,0],[1,1,0],[0,1,0]], "subdivisions": )" + sub +
           R"(}, {"quad": [[0,0,)" + z + "],[0,1," + z + "],[1,1," + z + "],[1,0," + z +
           R"(]], "subdivisions": )" + sub + "}]}";
}

// The measured error of the default 256 rays a patch at 8 × 8 cells (README): parallel
// squares 0.0009, perpendicular 0.0015 (absolute); the bound leaves a margin of about 3.
constexpr double closed_form_tolerance = 0.004;

TEST(RadiosityFormFactors, ParallelSquaresMatchHowellC11) {
    const double exact = parallel_rectangles(1, 1, 1);
    EXPECT_NEAR(exact, 0.19982, 5e-5);  // Howell's table value for a = b = c
    const Cast s = cast_scene(parallel_squares(1.0, 8));
    const double f01 = object_factor(s, s.f, 0, 1), f10 = object_factor(s, s.f, 1, 0);
    std::printf("C-11: exact %.6f, F01 %.6f, F10 %.6f, raw F01 %.6f\n", exact, f01, f10,
                object_factor(s, s.raw, 0, 1));
    EXPECT_NEAR(f01, exact, closed_form_tolerance);
    EXPECT_NEAR(f10, exact, closed_form_tolerance);
    EXPECT_NEAR(object_factor(s, s.raw, 0, 1), exact,
                closed_form_tolerance);  // before balancing too
    // Negative control: the same comparison against the squares 1.1 apart fails.
    EXPECT_GT(std::abs(f01 - parallel_rectangles(1, 1, 1.1)), closed_form_tolerance);
}

TEST(RadiosityFormFactors, PerpendicularSquaresMatchHowellC14) {
    const double exact = perpendicular_rectangles(1, 1, 1);
    EXPECT_NEAR(exact, 0.20004, 5e-5);  // Howell's table value for W = H = 1
    // Floor z = 0 facing up, wall x = 0 facing +x, sharing the edge x = z = 0.
    const Cast s = cast_scene(R"({"objects": [
        {"quad": [[0,0,0],[1,0,0],[1,1,0],[0,1,0]], "subdivisions": 8},
        {"quad": [[0,0,0],[0,1,0],[0,1,1],[0,0,1]], "subdivisions": 8}]})");
    const double f01 = object_factor(s, s.f, 0, 1);
    std::printf("C-14: exact %.6f, F01 %.6f, F10 %.6f\n", exact, f01, object_factor(s, s.f, 1, 0));
    EXPECT_NEAR(f01, exact, closed_form_tolerance);
    EXPECT_NEAR(object_factor(s, s.f, 1, 0), exact, closed_form_tolerance);
    // Negative control: against a wall of height 1.2 the same comparison fails.
    EXPECT_GT(std::abs(f01 - perpendicular_rectangles(1, 1.2, 1)), closed_form_tolerance);
}

TEST(RadiosityFormFactors, ErrorShrinksWithMoreRays) {
    const double exact = parallel_rectangles(1, 1, 1);
    std::vector<double> errors;
    for (const int rays : {4, 16, 64, 256, 1024}) {
        const Cast c = cast_scene(parallel_squares(1.0, 8), rays);
        errors.push_back(std::abs(object_factor(c, c.f, 0, 1) - exact));
        EXPECT_TRUE(std::isfinite(errors.back())) << rays;  // even where balancing cannot close
        std::printf("C-11 at %4d rays a patch: |error| %.2e (raw %.2e)\n", rays, errors.back(),
                    std::abs(object_factor(c, c.raw, 0, 1) - exact));
    }
    EXPECT_LT(errors.back(), errors[1]);  // 1024 rays against 16
}

constexpr const char* closed_room = R"({"lights": [], "objects": [
    {"box": {"min": [-1,-1,-1], "max": [1,1,1]}, "inward": true, "subdivisions": 3},
    {"sphere": {"level": 1, "radius": 0.4}}]})";

TEST(RadiosityFormFactors, ClosedRoomIsReciprocalAndClosed) {
    const Cast s = cast_scene(closed_room);
    EXPECT_EQ(s.stats.front_hits, s.stats.rays);  // every ray ends on a front face
    double worst_closure = 0.0, worst_reciprocity = 0.0, raw_reciprocity = 0.0;
    for (std::size_t i = 0; i < s.patches.size(); ++i) {
        worst_closure = std::max(worst_closure, std::abs(s.f.row_sum(i) - 1.0));
        EXPECT_NEAR(s.raw.row_sum(i), 1.0, 1e-12);
        for (std::uint64_t k = s.f.rows[i]; k < s.f.rows[i + 1]; ++k) {
            const std::size_t j = s.f.columns[k];
            const double aij = s.patches[i].area * s.f.values[k],
                         aji = s.patches[j].area * s.f.at(j, i);
            worst_reciprocity = std::max(worst_reciprocity, std::abs(aij - aji) / aij);
            raw_reciprocity = std::max(raw_reciprocity,
                                       std::abs(s.patches[i].area * s.raw.at(i, j) -
                                                s.patches[j].area * s.raw.at(j, i)) /
                                           aij);
        }
    }
    std::printf("closed room: closure %.3g, reciprocity %.3g, raw reciprocity %.3g\n",
                worst_closure, worst_reciprocity, raw_reciprocity);
    EXPECT_LT(worst_closure, 1e-10);
    EXPECT_LT(worst_reciprocity, 1e-10);
    EXPECT_LT(s.stats.closure_error, 1e-10);
    // Negative control: the raw ray estimate is not reciprocal, so the check can fail.
    EXPECT_GT(raw_reciprocity, 1e-2);
    EXPECT_GT(s.stats.raw_reciprocity_error, 1e-2);
}

scene::Scene furnace(double e, double rho) {
    auto s = scene::parse_scene(closed_room);
    for (auto& o : s.objects) {
        o.material.ke = dvec3(e);
        o.material.kd = dvec3(rho);
    }
    return s;
}

TEST(RadiositySolve, WhiteFurnaceGivesEOverOneMinusRho) {
    const double e = 0.2, rho = 0.5;
    const auto scene = furnace(e, rho);
    const auto sol = radiosity::solve_scene(scene);
    ASSERT_EQ(sol.radiosity.size(), 6u * 9u * 2u + 80u);
    // Jacobi's error bound: |B − B*| ≤ residual · max B / (1 − ρ).
    const double bound = scene.radiosity.tolerance * (e / (1 - rho)) / (1 - rho) * 1.01;
    double worst = 0.0;
    for (const auto& b : sol.radiosity)
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(b[c] - e / (1 - rho)));
    EXPECT_LT(worst, bound);
    EXPECT_LE(sol.stats.residual, scene.radiosity.tolerance);
    // Negative control: the same room without its ceiling (light escapes) is no furnace.
    auto open =
        scene::parse_scene(R"({"lights": [], "material": {"ke": [0.2,0.2,0.2], "kd": [0.5,0.5,0.5]},
      "objects": [{"quad": [[-1,-1,-1],[-1,-1,1],[1,-1,1],[1,-1,-1]], "subdivisions": 3},
                  {"quad": [[-1,-1,-1],[-1,1,-1],[-1,1,1],[-1,-1,1]], "subdivisions": 3}]})");
    const auto leaky = radiosity::solve_scene(open);
    double leaky_worst = 0.0;
    for (const auto& b : leaky.radiosity)
        leaky_worst = std::max(leaky_worst, std::abs(b.x - e / (1 - rho)));
    EXPECT_GT(leaky_worst, bound);
}

TEST(RadiositySolve, ResidualFallsEveryIteration) {
    const auto sol = radiosity::solve_scene(furnace(0.2, 0.8));
    ASSERT_GE(sol.stats.history.size(), 3u);
    for (std::size_t k = 1; k < sol.stats.history.size(); ++k) {
        EXPECT_LT(sol.stats.history[k].residual, sol.stats.history[k - 1].residual) << k;
        EXPECT_LT(sol.stats.history[k].unshot, sol.stats.history[k - 1].unshot) << k;
    }
    // From B = 0 the k-th residual of a uniform furnace is ρ^k (1 − ρ) / (1 − ρ^k): for ρ = 0.8
    // it first reaches 1e-4 at k = 35.
    EXPECT_NEAR(sol.stats.iterations, std::ceil(std::log(1e-4 / (0.2 + 1e-4)) / std::log(0.8)), 1);
}

// The solve's progress through core::ProgressFn: stage "solve", counting tenths of a decade of
// residual from the first (1 at B = 0) to the tolerance 1e-4, so 40 in all; strictly rising,
// the end once, the last detail naming the last iteration and its residual.
TEST(RadiositySolve, ReportsProgressInDecadesOfResidual) {
    struct Call {
        std::string stage;
        std::uint64_t done, total;
    };
    std::vector<Call> calls;
    radiosity::SolveOptions opts;
    opts.progress = [&](std::string_view stage, std::uint64_t done, std::uint64_t total) {
        calls.push_back({std::string(stage), done, total});
    };
    const auto sol = radiosity::solve_scene(furnace(0.2, 0.8), nullptr, opts);
    ASSERT_GE(calls.size(), 3u);
    EXPECT_EQ(calls.front().done, 0u);
    for (std::size_t k = 0; k < calls.size(); ++k) {
        EXPECT_EQ(calls[k].stage.substr(0, 6),
                  std::string("solve") + core::progress_detail_separator)
            << calls[k].stage;
        EXPECT_EQ(calls[k].total, 40u) << calls[k].stage;
        if (k > 0) {
            EXPECT_GT(calls[k].done, calls[k - 1].done)
                << k << " " << calls[k].stage << " after " << calls[k - 1].stage;
        }
    }
    EXPECT_EQ(calls.back().done, 40u);
    char last[64];
    std::snprintf(last, sizeof last, "iteration %d, residual %.2e", sol.stats.iterations,
                  sol.stats.residual);
    EXPECT_NE(calls.back().stage.find(last), std::string::npos)
        << calls.back().stage << " vs " << last;
    // ρ = 0.8 gains log10(1/0.8) ≈ 0.1 decade an iteration: about one report per iteration, not
    // one per residual only at the ends (negative control of the rising count).
    EXPECT_GT(calls.size(), sol.stats.history.size() / 2);
}

constexpr const char* lone_sphere = R"({"shading": "flat", "image": {"width": 96, "height": 96},
    "material": {"ka": [0,0,0], "ks": [0,0,0], "kd": [0.7, 0.5, 0.3], "ke": [0.05, 0, 0]},
    "lights": [{"position": [2, 3, 4, 1], "diffuse": [1, 0.9, 0.8]},
               {"position": [-1, 0.5, 1, 0], "diffuse": [0.3, 0.3, 0.5]}],
    "objects": [{"sphere": {"level": 2}}]})";

int max_difference(const raster::Image& a, const raster::Image& b) {
    int worst = 0;
    for (std::size_t i = 0; i < a.rgb.size(); ++i)
        worst = std::max(worst, std::abs(static_cast<int>(a.rgb[i]) - static_cast<int>(b.rgb[i])));
    return worst;
}

TEST(RadiositySolve, ConvexObjectGivesTheFlatRasterImage) {
    auto scene = scene::parse_scene(lone_sphere);
    scene.method = scene::Method::radiosity;
    const auto solution = radiosity::solve_scene(scene);
    EXPECT_EQ(solution.stats.nonzeros, 0u);  // no patch sees another
    const auto lit = radiosity::render(solution, scene);
    scene.method = scene::Method::raster;
    const auto drawn = render::render_scene(scene);
    ASSERT_EQ(lit.rgb.size(), drawn.rgb.size());
    EXPECT_LE(max_difference(lit, drawn), 1);
    // Through the method dispatch too.
    scene.method = scene::Method::radiosity;
    EXPECT_LE(max_difference(render::render_scene(scene), drawn), 1);
    // Negative control: with an ambient term the raster image is another one.
    scene.method = scene::Method::raster;
    scene.objects[0].material.ka = dvec3(0.2);
    scene.global_ambient = dvec3(1.0);
    EXPECT_GT(max_difference(lit, render::render_scene(scene)), 10);
}

constexpr const char* bleeding_room =
    R"({"lights": [{"position": [0.3, 0.6, 0.4, 1], "attenuation": [1, 0, 0.5]}],
    "material": {"kd": [0.7, 0.7, 0.7]},
    "objects": [
      {"box": {"min": [-1,-1,-1], "max": [1,1,1]}, "inward": true, "subdivisions": 4},
      {"quad": [[-0.3,0.99,-0.3],[0.3,0.99,-0.3],[0.3,0.99,0.3],[-0.3,0.99,0.3]], "subdivisions": 2,
       "material": {"ke": [4, 4, 4], "kd": [0, 0, 0]}},
      {"quad": [[-0.98,-1,-0.8],[-0.98,1,-0.8],[-0.98,1,0.8],[-0.98,-1,0.8]], "subdivisions": 3,
       "material": {"kd": [0.8, 0.1, 0.1]}},
      {"sphere": {"level": 2, "radius": 0.35, "center": [-0.4, -0.6, 0]}}]})";

TEST(RadiositySolve, EnergyBalancesToTheTolerance) {
    const auto scene = scene::parse_scene(bleeding_room);
    const auto sol = radiosity::solve_scene(scene);
    const auto& eb = sol.stats.energy;
    EXPECT_GT(eb.emitted.x, 0.0);
    EXPECT_GT(eb.direct.x, 0.0);
    // emitted + direct − absorbed − escaped = Σ_i A_i r_i exactly (r the final residual), and
    // |r_i| ≤ tolerance · max B: the gap is bounded by tolerance · max B · Σ A / (emitted + direct).
    double max_b = 0.0, total_area = 0.0;
    for (std::size_t i = 0; i < sol.patches.size(); ++i) {
        max_b = std::max({max_b, sol.radiosity[i].x, sol.radiosity[i].y, sol.radiosity[i].z});
        total_area += sol.patches[i].area;
    }
    const double in = std::min({eb.emitted.x + eb.direct.x, eb.emitted.y + eb.direct.y,
                                eb.emitted.z + eb.direct.z});
    EXPECT_LT(eb.relative_error(), scene.radiosity.tolerance * max_b * total_area / in);
    EXPECT_LT(eb.relative_error(), 1e-3);
    // Negative control: the raw (non-reciprocal) form factors do not conserve energy.
    std::vector<core::MeshBuffers> meshes;
    for (const auto& o : sol.objects) meshes.push_back(o.mesh);
    const rays::Engine engine(meshes);
    const auto raw = radiosity::cast_form_factors(engine, sol.patches, {.epsilon = 1e-5});
    std::vector<double> area;
    std::vector<dvec3> e, rho;
    for (const auto& p : sol.patches) {
        area.push_back(p.area);
        e.push_back(sol.objects[p.object].material.ke);
        rho.push_back(sol.objects[p.object].material.kd);
    }
    // Both solved to 1e-6: the reciprocal form factors balance to that, the raw ones do not.
    const auto reciprocal = radiosity::reciprocal_form_factors(raw, sol.patches);
    radiosity::SolveStats st;
    const auto b = radiosity::solve_system(reciprocal, area, e, rho, sol.direct, 1e-6, 10000, 0,
                                           st);
    const double fine_bound = 1e-6 * max_b * total_area / in;
    const double balanced =
        radiosity::energy_balance(reciprocal, area, e, rho, sol.direct, b).relative_error();
    const auto b_raw = radiosity::solve_system(raw, area, e, rho, sol.direct, 1e-6, 10000, 0, st);
    const double unbalanced =
        radiosity::energy_balance(raw, area, e, rho, sol.direct, b_raw).relative_error();
    std::printf(
        "energy gap: %.3g at tolerance 1e-4 (bound %.3g); at 1e-6: %.3g reciprocal, %.3g raw\n",
        eb.relative_error(), scene.radiosity.tolerance * max_b * total_area / in, balanced,
        unbalanced);
    EXPECT_LT(balanced, fine_bound);
    EXPECT_GT(unbalanced, 10 * fine_bound);
}

TEST(RadiositySolve, RedWallBleedsOntoTheWhiteSphere) {
    const auto sol = radiosity::solve_scene(scene::parse_scene(bleeding_room));
    // The sphere's patches facing the red wall (−x) against those facing +x.
    dvec3 toward(0.0), away(0.0);
    for (std::size_t i = 0; i < sol.patches.size(); ++i) {
        const auto& p = sol.patches[i];
        if (p.object != 3) continue;
        if (p.normal.x < -0.8) toward += sol.radiosity[i];
        if (p.normal.x > 0.8) away += sol.radiosity[i];
    }
    EXPECT_GT(toward.x / toward.y, 1.2 * away.x / away.y);
}

TEST(RadiositySolve, SameForEveryThreadCount) {
    const auto scene = scene::parse_scene(bleeding_room);
    const auto one = radiosity::solve_scene(scene, nullptr, {.threads = 1});
    const auto three = radiosity::solve_scene(scene, nullptr, {.threads = 3});
    ASSERT_EQ(one.radiosity.size(), three.radiosity.size());
    for (std::size_t i = 0; i < one.radiosity.size(); ++i)
        ASSERT_EQ(one.radiosity[i], three.radiosity[i]) << i;
}

TEST(RadiositySolve, DirectLightHonoursShadows) {
    // A floor under a small blocker, the light straight above: floor patches under it are dark.
    const auto sol =
        radiosity::solve_scene(scene::parse_scene(R"({"lights": [{"position": [0, 2, 0, 1]}],
        "objects": [{"quad": [[-1,0,-1],[-1,0,1],[1,0,1],[1,0,-1]], "subdivisions": 8},
                    {"quad": [[-0.3,1,-0.3],[0.3,1,-0.3],[0.3,1,0.3],[-0.3,1,0.3]]}]})"));
    int shadowed = 0, lit = 0;
    for (std::size_t i = 0; i < sol.patches.size(); ++i) {
        if (sol.patches[i].object != 0) continue;
        const dvec3 c = sol.patches[i].centroid();
        if (std::abs(c.x) < 0.1 && std::abs(c.z) < 0.1) {
            EXPECT_EQ(sol.direct[i], dvec3(0.0));
            ++shadowed;
        } else if (std::abs(c.x) > 0.7 || std::abs(c.z) > 0.7) {
            // Outside the shadow: max(N·L, 0) of Part 1 with no attenuation.
            const dvec3 l = glm::normalize(dvec3(0, 2, 0) - c);
            EXPECT_NEAR(sol.direct[i].x, l.y, 1e-12);
            ++lit;
        }
    }
    EXPECT_GT(shadowed, 0);
    EXPECT_GT(lit, 0);
}

std::string error_of(const std::string& json, const radiosity::SolveOptions& opts = {}) {
    try {
        auto s = scene::parse_scene(json);
        s.method = scene::Method::radiosity;
        radiosity::solve_scene(s, nullptr, opts);
    } catch (const core::InvalidInput& e) {
        return e.what();
    }
    return "";
}

TEST(RadiositySolve, BadInputIsRefusedWithItsReason) {
    EXPECT_EQ(error_of(R"({"objects": [{"sphere": {}, "material": {"kd": [1.2, 0, 0]}}]})")
                  .rfind("objects[0].material.kd: ", 0),
              0u);
    const std::string budget = error_of(R"({"objects": [{"sphere": {"level": 9}}]})",
                                        {.memory_budget = 64 << 20});
    EXPECT_NE(budget.find("5242880 triangles"), std::string::npos) << budget;
    EXPECT_NE(budget.find("memory budget of 64 MiB"), std::string::npos) << budget;
    const std::string many = error_of(R"({"objects": [{"box": {}, "subdivisions": 40}]})",
                                      {.memory_budget = 1 << 20});
    EXPECT_NE(many.find("19200"), std::string::npos) << many;
    EXPECT_NE(many.find("1 MiB"), std::string::npos) << many;
    // A white closed room with a light source never converges.
    const std::string stuck =
        error_of(R"({"lights": [], "radiosity": {"max_iterations": 50}, "objects": [
        {"box": {}, "inward": true, "material": {"kd": [1, 1, 1], "ke": [1, 1, 1]}}]})");
    EXPECT_EQ(stuck.rfind("radiosity: the residual is still", 0), 0u) << stuck;
    EXPECT_NE(error_of(R"({"radiosity": {"tolerance": 0}, "objects": [{"sphere": {}}]})")
                  .find("radiosity.tolerance"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"radiosity": {"rays": 0}, "objects": [{"sphere": {}}]})")
                  .find("radiosity.rays"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"radiosity": {"iterations": 3}, "objects": [{"sphere": {}}]})")
                  .find("radiosity.iterations"),
              std::string::npos);
    EXPECT_EQ(error_of(R"({})").rfind("radiosity: nothing to solve", 0), 0u);
}

}  // namespace
}  // namespace subdivkit
