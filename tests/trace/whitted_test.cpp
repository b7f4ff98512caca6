// The Whitted tracer against independent references (not its own output):
//  - closed form: the shadow of a sphere on a plane under a point light, decided per pixel by
//    intersecting the segment floor → light with the true sphere; inside it only the ambient
//    term, outside the diffuse term written out from SCENE_FORMAT.md; the boundary within a pixel;
//  - geometry: a mirror plane shows the sphere mirrored through the plane;
//  - Part 2's invariants: one convex object without kr traces to the phong raster image,
//    shadows off traces to the raster image of every object, max_depth 1 has no reflections;
//  - determinism over thread counts, and the rays it skips.
// Each check has a negative control that makes the same comparison fail.

#include "subdivkit/trace/whitted.h"
#include "subdivkit/raster/image.h"
#include "subdivkit/render/scene_render.h"
#include "subdivkit/scene/scene.h"

#include "subdivkit/core/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

namespace subdivkit {
namespace {

using glm::dvec3;

raster::Image render(const std::string& json, render::SceneRenderStats* stats = nullptr,
                     int threads = 0) {
    return render::render_scene(scene::parse_scene(json), nullptr,
                                {.threads = threads, .stats = stats});
}

/// The primary ray through pixel (x, y)'s centre by unprojecting the near and far points with
/// the inverse of projection · view: a second derivation of the camera, not the tracer's.
struct PixelRay {
    dvec3 origin, direction;
};
PixelRay pixel_ray(const scene::Scene& s, int x, int y) {
    const glm::dmat4 inv = glm::inverse(scene::projection_matrix(s) * scene::view_matrix(s.camera));
    const double nx = 2.0 * (x + 0.5) / s.image.width - 1.0,
                 ny = 1.0 - 2.0 * (y + 0.5) / s.image.height;
    const glm::dvec4 a = inv * glm::dvec4(nx, ny, -1.0, 1.0),
                     b = inv * glm::dvec4(nx, ny, 1.0, 1.0);
    const dvec3 pa = dvec3(a) / a.w, pb = dvec3(b) / b.w;
    return {s.camera.eye, glm::normalize(pb - pa)};
}

/// Smallest t > 0 where origin + t·d (d unit) meets the sphere, if any.
std::optional<double> hit_sphere(const dvec3& o, const dvec3& d, const dvec3& c, double r) {
    const dvec3 oc = o - c;
    const double b = glm::dot(oc, d), disc = b * b - (glm::dot(oc, oc) - r * r);
    if (disc < 0.0) return std::nullopt;
    const double t0 = -b - std::sqrt(disc), t1 = -b + std::sqrt(disc);
    if (t0 > 0.0) return t0;
    if (t1 > 0.0) return t1;
    return std::nullopt;
}

/// Pixels classified by a closed form: -1 excluded, else a class the image must show.
using Classes = std::vector<int>;

/// Counts pixels whose class disagrees with `shown(x, y)`, skipping excluded pixels and those
/// with a differently classified (or excluded) 8-neighbour: the boundary within a pixel.
struct Agreement {
    int checked = 0, mismatched = 0;
};
Agreement agree(const Classes& cls, int w, int h, const std::function<int(int, int)>& shown) {
    Agreement out;
    for (int y = 1; y + 1 < h; ++y)
        for (int x = 1; x + 1 < w; ++x) {
            const int c = cls[static_cast<std::size_t>(y * w + x)];
            if (c < 0) continue;
            bool interior = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    interior = interior &&
                               cls[static_cast<std::size_t>((y + dy) * w + x + dx)] == c;
            if (!interior) continue;
            ++out.checked;
            out.mismatched += shown(x, y) != c ? 1 : 0;
        }
    return out;
}

// ---- closed form: a sphere's shadow on a plane under a point light ------------------------------

std::string shadow_scene(bool shadows) {
    return std::string(R"({
      "image": {"width": 200, "height": 200, "background": [0, 0, 1]},
      "camera": {"eye": [0, 4, 5], "target": [0, -1, 0], "fovy": 50},
      "method": "raytrace", "raytrace": {"shadows": )") +
           (shadows ? "true" : "false") + R"(},
      "lights": [{"position": [1.5, 4, 1, 1], "ambient": [0.4, 0.4, 0.4]}],
      "objects": [
        {"sphere": {"level": 5, "center": [0, 0, 0], "radius": 1}, "material": {"kd": [0.8, 0, 0]}},
        {"quad": [[-6, -1, 6], [6, -1, 6], [6, -1, -6], [-6, -1, -6]],
         "material": {"ka": [0.5, 0.5, 0.5], "kd": [0.6, 0.6, 0.6], "ks": [0, 0, 0]}}]})";
}

struct ShadowCheck {
    Agreement shadow_class;  // class 1: in the closed-form shadow; 0: lit
    int worst_level = 0;     // largest |ours − closed form| in 8-bit levels over checked pixels
    int shadow_pixels = 0;
};

ShadowCheck check_shadow(bool shadows) {
    const auto s = scene::parse_scene(shadow_scene(shadows));
    const auto image = render(shadow_scene(shadows));
    const int w = s.image.width, h = s.image.height;
    const dvec3 light(1.5, 4, 1);
    Classes cls(static_cast<std::size_t>(w * h), -1);
    std::vector<double> expected(cls.size(), 0.0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const auto r = pixel_ray(s, x, y);
            if (hit_sphere(r.origin, r.direction, dvec3(0.0), 1.0)) continue;  // the sphere itself
            const double t = (-1.0 - r.origin.y) / r.direction.y;
            const dvec3 p = r.origin + t * r.direction;
            if (!(t > 0.0) || std::abs(p.x) > 6.0 || std::abs(p.z) > 6.0) continue;
            const dvec3 to_light = light - p;
            const double dist = glm::length(to_light);
            const auto blocker = hit_sphere(p, to_light / dist, dvec3(0.0), 1.0);
            const bool in_shadow = blocker && *blocker < dist;
            cls[static_cast<std::size_t>(y * w + x)] = in_shadow ? 1 : 0;
            // SCENE_FORMAT.md with ks = 0, att = spot = 1: ka·La + [lit] kd·Ld·max(N·L, 0), N = +y.
            expected[static_cast<std::size_t>(y * w + x)] =
                0.5 * 0.4 + (in_shadow ? 0.0 : 0.6 * to_light.y / dist);
        }
    ShadowCheck out;
    const std::uint8_t ambient_level = raster::to_8bit(0.2);
    out.shadow_class =
        agree(cls, w, h, [&](int x, int y) { return image.at(x, y)[1] == ambient_level ? 1 : 0; });
    for (int y = 1; y + 1 < h; ++y)
        for (int x = 1; x + 1 < w; ++x) {
            const auto i = static_cast<std::size_t>(y * w + x);
            if (cls[i] < 0) continue;
            out.shadow_pixels += cls[i];
            bool interior = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    interior = interior && cls[i + dy * w + dx] == cls[i];
            if (interior)
                out.worst_level =
                    std::max(out.worst_level,
                             std::abs(int(image.at(x, y)[1]) - int(raster::to_8bit(expected[i]))));
        }
    return out;
}

TEST(WhittedShadow, MatchesTheClosedFormShadowOfASphereOnAPlane) {
    const auto c = check_shadow(true);
    EXPECT_GT(c.shadow_pixels, 800);  // the shadow is a sizeable conic in the image
    EXPECT_GT(c.shadow_class.checked, 20000);
    // Off the boundary pixel, every pixel is in or out of the shadow as the closed form says,
    EXPECT_EQ(c.shadow_class.mismatched, 0);
    // and has the closed form's colour (rounding of a float colour: at most one level).
    EXPECT_LE(c.worst_level, 1);
}

TEST(WhittedShadow, NegativeControlWithoutShadowsFailsTheSameCheck) {
    const auto c = check_shadow(false);
    EXPECT_GT(c.shadow_class.mismatched, 500);
    EXPECT_GT(c.worst_level, 50);
}

// ---- geometry: a mirror plane reflects a sphere -------------------------------------------------

std::string mirror_scene(double kr) {
    return R"({
      "image": {"width": 160, "height": 160, "background": [0, 0, 0]},
      "camera": {"eye": [0, 1.5, 5], "target": [0, -1, 0], "fovy": 50},
      "method": "raytrace", "lights": [],
      "objects": [
        {"sphere": {"level": 5, "center": [0, 0.2, 0], "radius": 0.6},
         "material": {"ka": [0, 0, 0], "kd": [0, 0, 0], "ks": [0, 0, 0], "ke": [1, 0.5, 0]}},
        {"quad": [[-5, -1, 5], [5, -1, 5], [5, -1, -5], [-5, -1, -5]],
         "material": {"ka": [0, 0, 0], "kd": [0, 0, 0], "ks": [0, 0, 0], "kr": [)" +
           std::to_string(kr) + "," + std::to_string(kr) + "," + std::to_string(kr) + "]}}]}";
}

Agreement check_mirror(double kr) {
    const auto s = scene::parse_scene(mirror_scene(kr));
    const auto image = render(mirror_scene(kr));
    const int w = s.image.width, h = s.image.height;
    const dvec3 centre(0, 0.2, 0), mirrored(0, -2.2, 0);  // reflected through y = −1
    Classes cls(static_cast<std::size_t>(w * h), -1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const auto r = pixel_ray(s, x, y);
            if (hit_sphere(r.origin, r.direction, centre, 0.6)) continue;  // seen directly
            const double t = (-1.0 - r.origin.y) / r.direction.y;
            const dvec3 p = r.origin + t * r.direction;
            if (!(t > 0.0) || std::abs(p.x) > 5.0 || std::abs(p.z) > 5.0) continue;
            // Behind the mirror, the ray carries on straight into the mirror image of the sphere.
            cls[static_cast<std::size_t>(y * w + x)] =
                hit_sphere(r.origin, r.direction, mirrored, 0.6) ? 1 : 0;
        }
    return agree(cls, w, h, [&](int x, int y) { return image.at(x, y)[0] > 128 ? 1 : 0; });
}

TEST(WhittedMirror, AMirrorPlaneShowsTheSphereMirroredThroughIt) {
    const auto a = check_mirror(1.0);
    EXPECT_GT(a.checked, 10000);
    EXPECT_EQ(a.mismatched, 0);
}

TEST(WhittedMirror, NegativeControlWithoutKrFailsTheSameCheck) {
    EXPECT_GT(check_mirror(0.0).mismatched, 300);
}

// ---- Part 2's invariants ------------------------------------------------------------------------

/// Largest channel difference between two images over pixels away from edges: a pixel counts
/// when no 8-neighbour of it differs from it by more than 8 levels in `reference` (silhouettes,
/// occlusion boundaries and the terminator's steepest part are edges).
struct Difference {
    int compared = 0, worst = 0;
};
Difference off_edge_difference(const raster::Image& reference, const raster::Image& other) {
    Difference d;
    const int w = reference.width, h = reference.height;
    for (int y = 1; y + 1 < h; ++y)
        for (int x = 1; x + 1 < w; ++x) {
            bool edge = false;
            for (int dy = -1; dy <= 1 && !edge; ++dy)
                for (int dx = -1; dx <= 1 && !edge; ++dx)
                    for (int k = 0; k < 3; ++k)
                        edge = edge || std::abs(int(reference.at(x + dx, y + dy)[k]) -
                                                int(reference.at(x, y)[k])) > 8;
            if (edge) continue;
            ++d.compared;
            for (int k = 0; k < 3; ++k)
                d.worst = std::max(d.worst,
                                   std::abs(int(reference.at(x, y)[k]) - int(other.at(x, y)[k])));
        }
    return d;
}

constexpr const char* lone_sphere = R"({
  "image": {"width": 192, "height": 192, "background": [1, 0, 1]},
  "lights": [{"position": [1, 2, 3, 1], "ambient": [0.2, 0.2, 0.2]},
             {"position": [-2, 1, 1, 0], "diffuse": [0.3, 0.3, 0.6]},
             {"position": [0, 3, 1, 1], "spot_direction": [0, -1, -0.3], "spot_cutoff": 30, "spot_exponent": 2}],
  "objects": [{"sphere": {"level": 4}, "material": {"kd": [0.7, 0.5, 0.2]}}]})";

std::string with_method(std::string json, const std::string& extra) {
    json.insert(1, extra);
    return json;
}

TEST(WhittedInvariants, OneConvexObjectWithoutKrIsThePhongRasterImage) {
    for (const char* shading : {"phong", "blinn-phong"}) {
        const std::string mode = std::string(R"("shading": ")") + shading + "\", ";
        render::SceneRenderStats st;
        const auto traced = render(with_method(lone_sphere, mode + R"("method": "raytrace",)"),
                                   &st);
        const auto drawn = render(with_method(lone_sphere, mode + R"("method": "raster",)"));
        const auto d = off_edge_difference(drawn, traced);
        EXPECT_GT(d.compared, 15000) << shading;
        EXPECT_LE(d.worst, 1) << shading;  // float rounding of the interpolated point and normal
        EXPECT_EQ(st.trace.shadow, 0u);    // a lone convex object: no shadow ray needed
        EXPECT_GT(st.trace.shadow_skipped_convex, 0u);
        EXPECT_EQ(st.trace.reflection, 0u);
    }
}

constexpr const char* three_objects = R"({
  "image": {"width": 192, "height": 160, "background": [0.2, 0.3, 0.4]},
  "camera": {"eye": [0, 2, 6], "target": [0, 0, 0], "fovy": 40},
  "lights": [{"position": [2, 5, 3, 1], "ambient": [0.3, 0.3, 0.3]},
             {"position": [-1, 1, 1, 0], "diffuse": [0.3, 0.3, 0.3]}],
  "objects": [
    {"sphere": {"level": 4, "center": [-0.8, 0, 0], "radius": 0.8}, "material": {"kd": [0.8, 0.2, 0.2]}},
    {"box": {"min": [0.4, -1, -0.6], "max": [1.6, 0.4, 0.6]}, "material": {"kd": [0.2, 0.7, 0.3]}},
    {"quad": [[-4, -1, 4], [4, -1, 4], [4, -1, -4], [-4, -1, -4]], "subdivisions": 2,
     "material": {"kd": [0.7, 0.7, 0.7], "ks": [0, 0, 0]}}]})";

TEST(WhittedInvariants, ShadowsOffIsTheRasterImageOfEveryObject) {
    render::SceneRenderStats st;
    const auto traced = render(
        with_method(three_objects, R"("method": "raytrace", "raytrace": {"shadows": false},)"),
        &st);
    const auto drawn = render(with_method(three_objects, R"("method": "raster",)"));
    const auto d = off_edge_difference(drawn, traced);
    EXPECT_GT(d.compared, 20000);
    EXPECT_LE(d.worst, 1);
    EXPECT_EQ(st.trace.shadow, 0u);
}

TEST(WhittedInvariants, NegativeControlWithShadowsDiffersFromRaster) {
    render::SceneRenderStats st;
    const auto traced = render(with_method(three_objects, R"("method": "raytrace",)"), &st);
    const auto drawn = render(with_method(three_objects, R"("method": "raster",)"));
    EXPECT_GT(off_edge_difference(drawn, traced).worst, 40);
    EXPECT_GT(st.trace.shadow, 0u);
    EXPECT_GT(st.trace.shadow_skipped_zero, 0u);  // the floor's back, the spheres' dark sides
}

std::string mirrors(int depth, double kr) {
    const std::string k = std::to_string(kr);
    return R"({"image": {"width": 96, "height": 96}, "method": "raytrace", "raytrace": {"max_depth": )" +
           std::to_string(depth) + R"(}, "camera": {"eye": [0, 0.5, 5]},
      "objects": [
        {"sphere": {"level": 3, "center": [-0.7, 0, 0], "radius": 0.6}, "material": {"kr": [)" +
           k + "," + k + "," + k + R"(]}},
        {"sphere": {"level": 3, "center": [0.7, 0, 0], "radius": 0.6}, "material": {"kd": [0.1, 0.3, 0.8], "kr": [)" +
           k + "," + k + "," + k + R"(]}}]})";
}

TEST(WhittedInvariants, MaxDepthOneHasNoReflections) {
    render::SceneRenderStats st;
    const auto depth1 = render(mirrors(1, 0.8), &st);
    EXPECT_EQ(st.trace.reflection, 0u);
    EXPECT_EQ(depth1, render(mirrors(4, 0.0)));
    // The control: a second level adds reflections and changes the image.
    const auto depth2 = render(mirrors(2, 0.8), &st);
    EXPECT_GT(st.trace.reflection, 0u);
    EXPECT_NE(depth1, depth2);
}

TEST(WhittedInvariants, ReflectionsStopAtMaxDepth) {
    // Facing mirrors bounce a ray back and forth: deeper levels add rays until max_depth.
    render::SceneRenderStats a, b;
    (void)render(mirrors(3, 0.8), &a);
    (void)render(mirrors(6, 0.8), &b);
    EXPECT_GT(b.trace.reflection, a.trace.reflection);
}

TEST(Whitted, SameBytesOnAnyThreadCount) {
    const auto json = with_method(three_objects, R"("method": "raytrace", "ssaa": 2,)");
    const auto one = render(json, nullptr, 1);
    EXPECT_EQ(one, render(json, nullptr, 2));
    EXPECT_EQ(one, render(json, nullptr, 3));
    EXPECT_EQ(render(mirrors(5, 0.7), nullptr, 1), render(mirrors(5, 0.7), nullptr, 2));
}

TEST(Whitted, GouraudIsRejected) {
    auto s = scene::parse_scene(lone_sphere);
    s.shading = scene::Shading::gouraud;
    const auto objects = assembly::assemble(s);
    try {
        (void)trace::render(objects, s);
        FAIL() << "gouraud was accepted";
    } catch (const core::InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("gouraud"), std::string::npos) << e.what();
    }
}

// Progress: one "tiles traced" report per 32-pixel tile (192² pixels: 36 tiles), ending at
// the total, from 1 and 3 threads, and the image is the one traced without reports.
TEST(WhittedProgress, CountsEveryTileAndChangesNothing) {
    const auto scene = scene::parse_scene(with_method(lone_sphere, R"("method": "raytrace", )"));
    const auto plain = render::render_scene(scene, nullptr, {.threads = 1});
    for (int threads : {1, 3}) {
        std::uint64_t last = 0, total = 0;
        std::size_t calls = 0;
        // A named options object: GCC 12 -O3 warns (falsely) of an uninitialised std::function
        // in the temporary's skipped `radiosity` member.
        render::SceneRenderOptions opts{.threads = threads};
        opts.progress = [&](std::string_view stage, std::uint64_t d, std::uint64_t t) {
            EXPECT_EQ(stage, "tiles traced");
            EXPECT_TRUE(calls == 0 ? d == 0 : d > last) << d << " after " << last;
            last = d;
            total = t;
            ++calls;
        };
        const auto image = render::render_scene(scene, nullptr, opts);
        EXPECT_EQ(total, 36u);
        EXPECT_EQ(last, 36u);
        if (threads == 1) {
            EXPECT_EQ(calls, 37u);
        }
        EXPECT_EQ(image.rgb, plain.rgb);
    }
}

}  // namespace
}  // namespace subdivkit
