// Tests of the OpenGL reference itself against closed forms: before it can judge the bundled
// rasterizer, every pixel it draws of a plane must equal SCENE_FORMAT.md's equation evaluated
// here, independently, in double precision at the point the pixel centre's ray hits.

#include "gl_reference/reference_renderer.h"

#include "subdivkit/core/error.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ostream>
#include <string>
#include <vector>

using namespace subdivkit;
using gl_reference::ReferenceRenderer;
using gl_reference::RenderedImage;
using glm::dvec3;

namespace {

ReferenceRenderer& renderer() {
    static ReferenceRenderer r;  // one context for the whole binary
    return r;
}

/// SCENE_FORMAT.md's lighting, written out a second time from the text (not from the shader).
dvec3 expected_color(const scene::Scene& s, dvec3 p, dvec3 n, bool back_face) {
    const scene::Material& m = back_face && s.two_sided && s.back_material ? *s.back_material
                                                                           : s.material;
    if (back_face && s.two_sided) n = -n;
    const bool halfway = s.specular ? *s.specular == scene::SpecularModel::halfway
                                    : s.shading != scene::Shading::phong;
    const dvec3 v = s.local_viewer ? glm::normalize(s.camera.eye - p)
                                   : -glm::normalize(s.camera.target - s.camera.eye);
    dvec3 c = m.ke + s.global_ambient * m.ka;
    for (const scene::Light& light : s.lights) {
        dvec3 l;
        double att = 1.0, spot = 1.0;
        if (light.position.w == 0.0) {
            l = glm::normalize(dvec3(light.position));
        } else {
            const dvec3 at = dvec3(light.position) / light.position.w;
            const double d = glm::length(at - p);
            l = (at - p) / d;
            att = 1.0 /
                  (light.attenuation.x + light.attenuation.y * d + light.attenuation.z * d * d);
            if (light.spot_cutoff < 180.0) {
                const double sdot = glm::dot(-l, glm::normalize(light.spot_direction));
                if (sdot < std::cos(light.spot_cutoff * M_PI / 180.0)) spot = 0.0;
                else spot = light.spot_exponent == 0.0 ? 1.0 : std::pow(sdot, light.spot_exponent);
            }
        }
        const double n_dot_l = glm::dot(n, l);
        const double base = halfway ? std::max(glm::dot(n, glm::normalize(l + v)), 0.0)
                                    : std::max(glm::dot(2.0 * n_dot_l * n - l, v), 0.0);
        double spec = base == 0.0 ? 0.0 : std::pow(base, m.shininess);
        if (s.specular_gate && n_dot_l <= 0.0) spec = 0.0;
        const double ambient_scale = s.attenuate_ambient ? att * spot : 1.0;
        c += m.ka * light.ambient * ambient_scale +
             att * spot *
                 (m.kd * light.diffuse * std::max(n_dot_l, 0.0) + m.ks * light.specular * spec);
    }
    return glm::clamp(c, 0.0, 1.0);
}

int to_byte(double c) { return static_cast<int>(std::lround(255.0 * std::clamp(c, 0.0, 1.0))); }

/// The world point where pixel (x, y)'s centre ray (row 0 = top) meets the plane through `q`
/// with normal `n`; built from the camera's own basis, not from a projection matrix.
dvec3 pixel_on_plane(const scene::Scene& s, int x, int y, dvec3 q, dvec3 n) {
    const dvec3 f = glm::normalize(s.camera.target - s.camera.eye);
    const dvec3 r = glm::normalize(glm::cross(f, s.camera.up));
    const dvec3 u = glm::cross(r, f);
    const double t = std::tan(s.camera.fovy * M_PI / 360.0);
    const double aspect = static_cast<double>(s.image.width) / s.image.height;
    const double ndc_x = 2.0 * (x + 0.5) / s.image.width - 1.0;
    const double ndc_y = 1.0 - 2.0 * (y + 0.5) / s.image.height;
    const dvec3 dir = f + ndc_x * t * aspect * r + ndc_y * t * u;
    const double along = glm::dot(q - s.camera.eye, n) / glm::dot(dir, n);
    return s.camera.eye + along * dir;
}

/// A square [−k, k]² in the z = 0 plane, two counter-clockwise triangles, normals +z.
core::MeshBuffers square(double k = 4.0, bool with_normals = true) {
    core::MeshBuffers b;
    const float h = static_cast<float>(k);
    b.positions = {-h, -h, 0, h, -h, 0, h, h, 0, -h, h, 0};
    if (with_normals) b.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    b.indices = {0, 1, 2, 0, 2, 3};
    return b;
}

scene::Scene small_scene(scene::Shading shading) {
    scene::Scene s;
    s.image.width = 96;
    s.image.height = 64;
    s.image.background = {0.25, 0.5, 0.75};
    s.shading = shading;
    return s;
}

std::string rgb_at(const RenderedImage& im, int x, int y) {
    return std::to_string(im.at(x, y, 0)) + "," + std::to_string(im.at(x, y, 1)) + "," +
           std::to_string(im.at(x, y, 2));
}

}  // namespace

TEST(ReferenceRenderer, RunsOnLlvmpipeWithACoreContext) {
    const std::string description = renderer().renderer_description();
    EXPECT_NE(description.find("llvmpipe"), std::string::npos) << description;
    EXPECT_NE(description.find("Core Profile"), std::string::npos) << description;
}

//        C (−1, 2)
//        |\          centroid (0, 0, 0), geometric normal +z; with the default light at
//        | \         (1, 2, 3): L = (1, 2, 3)/√14, V = +z, N·L = 3/√14, and (flat's default
//        |  \        specular is halfway) N·H = (3/√14 + 1)/‖L + V‖.
//  A(−1,−1)--B(2,−1)
TEST(ReferenceRenderer, FlatTriangleIsOneColourGivenByTheFormula) {
    core::MeshBuffers tri;
    tri.positions = {-1, -1, 0, 2, -1, 0, -1, 2, 0};
    tri.indices = {0, 1, 2};
    const scene::Scene s = small_scene(scene::Shading::flat);
    const RenderedImage im = renderer().render(tri, s);

    const double r14 = std::sqrt(14.0);
    const double n_dot_l = 3.0 / r14;
    const double len_l_plus_v = std::sqrt(2.0 + 2.0 * n_dot_l);
    const double n_dot_h = (n_dot_l + 1.0) / len_l_plus_v;
    const double c = 0.8 * n_dot_l + 0.5 * std::pow(n_dot_h, 32.0);  // ka·La = 0 by default
    const int expected = to_byte(c);

    int covered = 0;
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) {
            if (!im.is_covered(x, y)) {
                ASSERT_EQ(rgb_at(im, x, y), "64,128,191") << "background at " << x << "," << y;
                continue;
            }
            ++covered;
            for (int k = 0; k < 3; ++k)
                ASSERT_NEAR(im.at(x, y, k), expected, 1) << "pixel " << x << "," << y;
        }
    EXPECT_TRUE(im.is_covered(48, 32));
    EXPECT_FALSE(im.is_covered(95, 0));  // the top-right corner lies outside the hypotenuse
    EXPECT_GT(covered, 1000);
}

TEST(ReferenceRenderer, RowZeroIsTheTopOfTheImage) {
    core::MeshBuffers tri;  // only above y = 0.2 in world space
    tri.positions = {-1, 0.2f, 0, 1, 0.2f, 0, 0, 1, 0};
    tri.indices = {0, 1, 2};
    const RenderedImage im = renderer().render(tri, small_scene(scene::Shading::flat));
    int top = 0, bottom = 0;
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x)
            if (im.is_covered(x, y)) ++(y < im.height / 2 ? top : bottom);
    EXPECT_GT(top, 100);
    EXPECT_EQ(bottom, 0);
}

struct PlaneCase {
    const char* name;
    void (*adjust)(scene::Scene&);
    bool with_normals = true;
};

void PrintTo(const PlaneCase& c, std::ostream* os) { *os << c.name; }

class PlaneLighting : public ::testing::TestWithParam<std::tuple<PlaneCase, scene::Shading>> {};

// Per-fragment modes light the point each pixel's ray hits; for a plane every normal equals the
// plane's, so the whole image is the equation evaluated at ray–plane intersections.
TEST_P(PlaneLighting, EveryPixelMatchesTheEquationAtItsRayHit) {
    const auto& [c, shading] = GetParam();
    scene::Scene s = small_scene(shading);
    c.adjust(s);
    const RenderedImage im = renderer().render(square(8.0, c.with_normals), s);
    const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(glm::dmat3(s.model_matrix)));
    const dvec3 n_world = glm::normalize(normal_matrix * dvec3(0, 0, 1));
    const dvec3 q_world = dvec3(s.model_matrix * glm::dvec4(0, 0, 0, 1));
    int checked = 0, off_by_one = 0;
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) {
            ASSERT_TRUE(im.is_covered(x, y))
                << "the square fills the view; pixel " << x << "," << y;
            const dvec3 p = pixel_on_plane(s, x, y, q_world, n_world);
            const bool back = glm::dot(n_world, s.camera.eye - p) < 0.0;
            const dvec3 e = expected_color(s, p, n_world, back);
            for (int k = 0; k < 3; ++k) {
                const int d = std::abs(im.at(x, y, k) - to_byte(e[k]));
                ASSERT_LE(d, 1) << c.name << ": pixel " << x << "," << y << " channel " << k
                                << " is " << int{im.at(x, y, k)} << ", expected " << to_byte(e[k])
                                << " (" << e[k] << ")";
                off_by_one += d;
            }
            ++checked;
        }
    EXPECT_EQ(checked, s.image.width * s.image.height);
    EXPECT_LT(off_by_one, checked / 10) << "rounding-boundary disagreements only";
}

namespace {
scene::Light point_light(dvec3 at) {
    scene::Light l;
    l.position = glm::dvec4(at, 1.0);
    return l;
}
const PlaneCase plane_cases[] = {
    {"defaults", [](scene::Scene&) {}},
    {"reflect", [](scene::Scene& s) { s.specular = scene::SpecularModel::reflect; }},
    {"halfway", [](scene::Scene& s) { s.specular = scene::SpecularModel::halfway; }},
    {"close_light_and_low_shininess",
     [](scene::Scene& s) {
         s.lights = {point_light({0.3, -0.2, 0.6})};
         s.material.shininess = 5.0;
     }},
    {"specular_gate",
     [](scene::Scene& s) {
         // A grazing light below the horizon of part of the tilted view: N·L < 0 there.
         s.lights = {point_light({0.0, 3.0, -0.3})};
         s.specular_gate = true;
         s.specular = scene::SpecularModel::reflect;
         s.material.shininess = 2.0;
     }},
    {"no_gate_below_horizon",
     [](scene::Scene& s) {
         s.lights = {point_light({0.0, 3.0, -0.3})};
         s.specular = scene::SpecularModel::reflect;
         s.material.shininess = 2.0;
     }},
    {"viewer_at_infinity", [](scene::Scene& s) { s.local_viewer = false; }},
    {"directional_light",
     [](scene::Scene& s) { s.lights[0].position = glm::dvec4(-1.0, 0.5, 2.0, 0.0); }},
    {"attenuation_and_ambient",
     [](scene::Scene& s) {
         s.lights[0].attenuation = {0.5, 0.2, 0.05};
         s.lights[0].ambient = {0.9, 0.6, 0.3};
         s.material.ka = {0.5, 0.4, 0.3};
     }},
    {"unattenuated_ambient",
     [](scene::Scene& s) {
         s.lights[0].attenuation = {0.5, 0.2, 0.05};
         s.lights[0].ambient = {0.9, 0.6, 0.3};
         s.material.ka = {0.5, 0.4, 0.3};
         s.attenuate_ambient = false;
     }},
    {"spot_light",
     [](scene::Scene& s) {
         s.lights = {point_light({0.2, 0.1, 2.0})};
         s.lights[0].spot_direction = {-0.1, 0.0, -1.0};
         s.lights[0].spot_cutoff = 20.0;
         s.lights[0].spot_exponent = 8.0;
         s.lights[0].ambient = {0.5, 0.5, 0.5};
         s.material.ka = {0.4, 0.4, 0.4};
     }},
    {"hard_spot_light",
     [](scene::Scene& s) {
         s.lights = {point_light({0.0, 0.0, 2.0})};
         s.lights[0].spot_cutoff = 15.0;
     }},
    {"global_ambient_and_emission",
     [](scene::Scene& s) {
         s.global_ambient = {0.2, 0.3, 0.4};
         s.material.ka = {0.5, 1.0, 0.25};
         s.material.ke = {0.1, 0.0, 0.05};
         s.material.kd = {0.3, 0.5, 0.7};
     }},
    {"eight_coloured_lights",
     [](scene::Scene& s) {
         s.lights.clear();
         for (int i = 0; i < 8; ++i) {
             const double a = i * M_PI / 4.0;
             scene::Light l = point_light({1.5 * std::cos(a), 1.5 * std::sin(a), 1.0 + 0.1 * i});
             l.diffuse = {0.1 * (i % 3), 0.05 * i, 0.3 - 0.03 * i};
             l.specular = {0.2, 0.1 * (i % 2), 0.05};
             s.lights.push_back(l);
         }
     }},
    {"saturating_light",
     [](scene::Scene& s) {
         s.lights[0].diffuse = {3.0, 1.0, 0.2};
     }},
    {"rotated_model",
     [](scene::Scene& s) {
         // Turned 35° about y and moved back: normals go through the inverse transpose.
         const double a = 35.0 * M_PI / 180.0;
         s.model_matrix = glm::dmat4(std::cos(a), 0, -std::sin(a), 0, 0, 1, 0, 0, std::sin(a), 0,
                                     std::cos(a), 0, 0.1, 0, -0.5, 1);
     }},
    {"stretched_model",
     [](scene::Scene& s) {
         // Anisotropic scale plus shear; the plane's normal is no longer the normal's image.
         s.model_matrix = glm::dmat4(2.0, 0, 0, 0, 0.3, 1.5, 0.4, 0, 0, 0, 1.0, 0, 0, 0, 0, 1);
     }},
    {"no_normals_uses_face_normals", [](scene::Scene&) {}, false},
    {"seen_from_behind_two_sided",
     [](scene::Scene& s) {
         s.camera.eye = {0.5, -0.3, -3.0};
         s.cull = scene::Cull::none;
         s.two_sided = true;
         s.back_material = scene::Material{.ka = {0.1, 0.1, 0.1},
                                           .kd = {0.2, 0.7, 0.4},
                                           .ks = {0.9, 0.3, 0.1},
                                           .shininess = 12.0,
                                           .ke = {}};
         s.lights[0].position = {-1.0, 1.0, -2.0, 1.0};
     }},
    {"seen_from_behind_one_sided",
     [](scene::Scene& s) {
         s.camera.eye = {0.5, -0.3, -3.0};
         s.cull = scene::Cull::none;
         s.lights[0].position = {-1.0, 1.0, -2.0, 1.0};
         s.specular = scene::SpecularModel::reflect;
     }},
};
}  // namespace

INSTANTIATE_TEST_SUITE_P(
    Scenes, PlaneLighting,
    ::testing::Combine(::testing::ValuesIn(plane_cases),
                       ::testing::Values(scene::Shading::phong, scene::Shading::blinn_phong)),
    [](const auto& test_info) {
        return std::string(std::get<0>(test_info.param).name) + "_" +
               (std::get<1>(test_info.param) == scene::Shading::phong ? "phong" : "blinn_phong");
    });

namespace {

/// The barycentric weights of the point `p` in the 2-D triangle (a, b, c).
dvec3 barycentric(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
    auto cross = [](glm::dvec2 u, glm::dvec2 v) { return u.x * v.y - u.y * v.x; };
    const double area = cross(b - a, c - a);
    return {cross(b - p, c - p) / area, cross(c - p, a - p) / area, cross(a - p, b - p) / area};
}

}  // namespace

// Gouraud with kd = 1, a directional light along +z and nothing else lights a vertex with its
// normal's z; the three z below make the colour ramp 1 → 0.5 → 0 across a tilted triangle.
// `perspective` must weigh the corners by λᵢ/wᵢ, `linear` by the screen-space λᵢ.
TEST(ReferenceRenderer, GouraudInterpolatesVertexColoursPerspectiveOrLinear) {
    core::MeshBuffers tri;
    tri.positions = {-1.2f, -1.0f, -3.0f, 1.2f, -0.8f, 0.5f, 0.0f, 1.0f, 1.0f};
    const double zs[3] = {1.0, 0.5, 0.0};
    for (double z : zs) {
        const double xy = std::sqrt(1.0 - z * z);
        tri.normals.insert(tri.normals.end(),
                           {static_cast<float>(xy), 0.0f, static_cast<float>(z)});
    }
    tri.indices = {0, 1, 2};
    scene::Scene s = small_scene(scene::Shading::gouraud);
    s.image.width = 80;
    s.image.height = 80;
    s.material = scene::Material{.ka = {}, .kd = {1, 1, 1}, .ks = {}, .shininess = 1, .ke = {}};
    s.lights[0].position = {0, 0, 1, 0};

    const glm::dmat4 mvp = glm::perspective(glm::radians(45.0), 1.0, 0.1, 100.0) *
                           glm::lookAt(dvec3(0, 0, 3), dvec3(0), dvec3(0, 1, 0));
    glm::dvec2 screen[3];
    double w[3];
    for (int k = 0; k < 3; ++k) {
        const glm::dvec4 clip = mvp * glm::dvec4(tri.positions[3 * k], tri.positions[3 * k + 1],
                                                 tri.positions[3 * k + 2], 1.0);
        w[k] = clip.w;
        screen[k] = {(clip.x / clip.w + 1.0) * 0.5 * s.image.width,
                     (1.0 - clip.y / clip.w) * 0.5 * s.image.height};
    }
    RenderedImage images[2];
    for (auto mode : {scene::Interpolation::perspective, scene::Interpolation::linear}) {
        s.interpolation = mode;
        const RenderedImage im = renderer().render(tri, s);
        int checked = 0;
        for (int y = 0; y < im.height; ++y)
            for (int x = 0; x < im.width; ++x) {
                dvec3 l = barycentric({x + 0.5, y + 0.5}, screen[0], screen[1], screen[2]);
                const double margin = 0.02;  // keep clear of the edges' coverage rule
                if (l.x < margin || l.y < margin || l.z < margin) continue;
                ASSERT_TRUE(im.is_covered(x, y)) << x << "," << y;
                if (mode == scene::Interpolation::perspective) {
                    l = dvec3(l.x / w[0], l.y / w[1], l.z / w[2]);
                    l /= l.x + l.y + l.z;
                }
                const double c = l.x * zs[0] + l.y * zs[1] + l.z * zs[2];
                ASSERT_NEAR(im.at(x, y, 0), to_byte(c), 1) << x << "," << y;
                ++checked;
            }
        EXPECT_GT(checked, 500);
        images[mode == scene::Interpolation::linear] = im;
    }
    int max_gap = 0;  // the two modes must really differ on this strongly tilted triangle
    for (std::size_t i = 0; i < images[0].rgb.size(); ++i)
        max_gap = std::max(max_gap, std::abs(images[0].rgb[i] - images[1].rgb[i]));
    EXPECT_GT(max_gap, 20);
}

TEST(ReferenceRenderer, CullingFollowsCounterClockwiseFronts) {
    core::MeshBuffers ccw, cw;
    ccw.positions = {-1, -1, 0, 1, -1, 0, 0, 1, 0};
    ccw.indices = {0, 1, 2};
    cw = ccw;
    cw.indices = {0, 2, 1};
    scene::Scene s = small_scene(scene::Shading::flat);
    auto covered = [&](const core::MeshBuffers& m, scene::Cull cull) {
        s.cull = cull;
        return renderer().render(m, s).is_covered(48, 32);
    };
    EXPECT_TRUE(covered(ccw, scene::Cull::back));
    EXPECT_FALSE(covered(ccw, scene::Cull::front));
    EXPECT_TRUE(covered(ccw, scene::Cull::none));
    EXPECT_FALSE(covered(cw, scene::Cull::back));
    EXPECT_TRUE(covered(cw, scene::Cull::front));
    EXPECT_TRUE(covered(cw, scene::Cull::none));
}

// A clockwise triangle seen from the front side of its plane is a back face; two-sided, it is lit
// with −N (here +z, facing the camera) and the back material.
TEST(ReferenceRenderer, TwoSidedLightsBackFacesWithFlippedNormalAndBackMaterial) {
    core::MeshBuffers tri;
    tri.positions = {-1, -1, 0, -1, 2, 0, 2, -1, 0};  // clockwise from +z: normal −z
    tri.indices = {0, 1, 2};
    scene::Scene s = small_scene(scene::Shading::flat);
    s.cull = scene::Cull::none;
    s.two_sided = true;
    s.back_material = scene::Material{
        .ka = {}, .kd = {0.2, 0.6, 0.4}, .ks = {0.3, 0.0, 0.1}, .shininess = 4.0, .ke = {}};
    const RenderedImage im = renderer().render(tri, s);
    const double n_dot_l = 3.0 / std::sqrt(14.0);
    const double spec = std::pow((n_dot_l + 1.0) / std::sqrt(2.0 + 2.0 * n_dot_l), 4.0);
    const dvec3 expected = dvec3(0.2, 0.6, 0.4) * n_dot_l + dvec3(0.3, 0.0, 0.1) * spec;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(im.at(48, 32, k), to_byte(expected[k]), 1);

    s.two_sided = false;  // one-sided: N = −z points away from light and viewer: black
    const RenderedImage one = renderer().render(tri, s);
    EXPECT_TRUE(one.is_covered(48, 32));
    EXPECT_EQ(rgb_at(one, 48, 32), "0,0,0");
}

// Two triangles covering the centre: the nearer one (normal +z, lit) must win in either draw
// order; the farther one has normals along +x and a light along +z, so it would be black.
TEST(ReferenceRenderer, NearerTriangleWinsWhateverTheDrawOrder) {
    core::MeshBuffers m;
    m.positions = {-1, -1, 0.5f, 1, -1, 0.5f, 0, 1, 0.5f, -1, -1, -0.5f, 1, -1, -0.5f, 0, 1, -0.5f};
    m.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 1, 0, 0};
    scene::Scene s = small_scene(scene::Shading::gouraud);
    s.lights[0].position = {0, 0, 1, 0};
    s.material.ks = {0, 0, 0};
    for (auto order : {std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5}, {3, 4, 5, 0, 1, 2}}) {
        m.indices = order;
        const RenderedImage im = renderer().render(m, s);
        EXPECT_EQ(rgb_at(im, 48, 32), "204,204,204");  // round(255 · 0.8)
    }
}

TEST(ReferenceRenderer, RejectsBadInputWithAClearError) {
    core::MeshBuffers tri;
    tri.positions = {-1, -1, 0, 1, -1, 0, 0, 1, 0};
    tri.indices = {0, 1, 3};
    scene::Scene s = small_scene(scene::Shading::flat);
    EXPECT_THROW(renderer().render(tri, s), core::InvalidInput);
    tri.indices = {0, 1, 2};
    tri.normals = {0, 0, 1};
    s.shading = scene::Shading::phong;
    EXPECT_THROW(renderer().render(tri, s), core::InvalidInput);
    tri.normals.clear();
    gl_reference::Perturbation nearer;
    nearer.near_clip_scale = 0.5;  // the near plane would still clip: not a perturbation
    EXPECT_THROW(renderer().render(tri, s, nearer), core::InvalidInput);
    gl_reference::Perturbation nan;
    nan.color_scale = std::nan("");
    EXPECT_THROW(renderer().render(tri, s, nan), core::InvalidInput);
}

TEST(ReferenceRenderer, EmptyMeshGivesTheBackground) {
    const RenderedImage im = renderer().render({}, small_scene(scene::Shading::phong));
    for (int y = 0; y < im.height; y += 7)
        for (int x = 0; x < im.width; x += 5) {
            EXPECT_FALSE(im.is_covered(x, y));
            EXPECT_EQ(rgb_at(im, x, y), "64,128,191");
        }
}

TEST(ReferenceRenderer, FillFalseDrawsNoTriangles) {
    scene::Scene s = small_scene(scene::Shading::phong);
    s.fill = false;
    const RenderedImage im = renderer().render(square(), s);
    for (auto c : im.covered) ASSERT_EQ(c, 0);
    EXPECT_EQ(rgb_at(im, 48, 32), "64,128,191");
}

// ssaa = 2 on a half-covered pixel row: a vertical edge through the middle of pixel column 48
// (x = 0 in world space for a 96-wide image) covers one of its two sample columns, so that
// pixel is the mean of the lit colour and the background.
TEST(ReferenceRenderer, SsaaAveragesClampedSamples) {
    core::MeshBuffers right_half;  // x in [0, 8]: the right half of the view
    right_half.positions = {0, -8, 0, 8, -8, 0, 8, 8, 0, 0, 8, 0};
    right_half.indices = {0, 1, 2, 0, 2, 3};
    scene::Scene s = small_scene(scene::Shading::flat);
    s.material =
        scene::Material{.ka = {}, .kd = {}, .ks = {}, .shininess = 1, .ke = {3.0, 1.0, 0.0}};
    s.image.background = {0.0, 0.0, 1.0};
    s.ssaa = 2;
    const RenderedImage im = renderer().render(right_half, s);
    // Column 47 covers world x in [−w, 0): background. Column 48 is fully right of x = 0.
    EXPECT_EQ(rgb_at(im, 47, 10), "0,0,255");
    EXPECT_EQ(rgb_at(im, 48, 10), "255,255,0");  // ke clamps to (1, 1, 0)
    s.image.width = 95;  // odd: the edge now splits pixel 47 into one background and one lit sample
    const RenderedImage odd = renderer().render(right_half, s);
    EXPECT_EQ(rgb_at(odd, 47, 10), "128,128,128");  // round(255 · 0.5) per channel
    EXPECT_TRUE(odd.is_covered(47, 10));
}
