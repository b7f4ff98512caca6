// The bundled rasterizer against real OpenGL (Mesa's llvmpipe): every example scene in
// data/scenes/*.json, in every shading mode, with the mesh the scene is meant for, must give
// PSNR ≥ 40 dB and at most 1 % of pixels off by more than 2/255, outside a one-pixel band
// along the silhouettes of either image. A failure leaves ours, OpenGL's and a difference
// image in the build tree (tests/gl_reference/failures/) and prints their paths; with
// SUBDIVKIT_GL_KEEP_IMAGES set, passing cases leave theirs there too.

#include "gl_reference/image_compare.h"
#include "gl_reference/reference_renderer.h"
#include "gl_reference/scene_meshes.h"

#include "subdivkit/core/error.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/scene/scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

using namespace subdivkit;
namespace fs = std::filesystem;

namespace {

constexpr double min_psnr_db = 40.0;
constexpr double max_differing_fraction = 0.01;
constexpr int tolerance = 2;  // in 1/255 steps

fs::path source_dir() {
    if (const char* env = std::getenv("SUBDIVKIT_SOURCE_DIR"); env != nullptr && *env != '\0')
        return env;
    return SUBDIVKIT_SOURCE_DIR_FALLBACK;
}

std::vector<fs::path> example_scenes() {
    std::vector<fs::path> out;
    const fs::path dir = source_dir() / "data" / "scenes";
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec))
        if (entry.is_regular_file() && entry.path().extension() == ".json")
            out.push_back(entry.path());
    std::sort(out.begin(), out.end());
    return out;
}

gl_reference::ReferenceRenderer& opengl() {
    static gl_reference::ReferenceRenderer r;
    return r;
}

/// Our image, and its coverage from the depth buffer (a pixel is covered when any of its
/// samples was drawn): draw() into a framebuffer cleared as render() clears it, then resolve().
gl_reference::RenderedImage render_ours(const core::MeshBuffers& mesh, const scene::Scene& s) {
    const int ssaa = s.ssaa;
    raster::Framebuffer fb(s.image.width * ssaa, s.image.height * ssaa);
    fb.clear(s.image.background);
    raster::draw(mesh, s, fb);
    const raster::Image image = raster::resolve(fb, ssaa);
    EXPECT_TRUE(image == raster::render(mesh, s)) << "render() differs from draw() + resolve()";

    gl_reference::RenderedImage out;
    out.width = image.width;
    out.height = image.height;
    out.rgb = image.rgb;
    out.covered.assign(static_cast<std::size_t>(out.width) * out.height, 0);
    for (int y = 0; y < fb.height(); ++y)
        for (int x = 0; x < fb.width(); ++x)
            if (fb.depth(x, y) < 1.0f)
                out.covered[static_cast<std::size_t>(y / ssaa) * out.width + x / ssaa] = 1;
    return out;
}

struct Case {
    std::string name;       // test name: scene stem + mode
    fs::path scene_file;    // empty for the built-in cases
    scene::Shading shading;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

const scene::Shading all_modes[] = {scene::Shading::flat, scene::Shading::gouraud,
                                    scene::Shading::phong, scene::Shading::blinn_phong};

std::string mode_name(scene::Shading s) {
    std::string n(scene::to_string(s));
    std::replace(n.begin(), n.end(), '-', '_');
    return n;
}

std::string identifier(std::string s) {
    for (char& c : s)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return s;
}

std::vector<Case> example_cases() {
    std::vector<Case> out;
    for (const fs::path& file : example_scenes())
        for (scene::Shading mode : all_modes)
            out.push_back({identifier(file.stem().string()) + "_" + mode_name(mode), file, mode});
    return out;
}

void compare_and_report(const std::string& name, const core::MeshBuffers& mesh,
                        const scene::Scene& s) {
    const gl_reference::RenderedImage gl = opengl().render(mesh, s);
    const gl_reference::RenderedImage ours = render_ours(mesh, s);
    const auto band = gl_reference::silhouette_band(ours, gl);
    const auto c = gl_reference::compare_images(ours, gl, band, tolerance);

    std::size_t covered = 0;
    for (auto v : gl.covered) covered += v;
    EXPECT_GT(covered, gl.covered.size() / 100) << name << ": the mesh should fill some of the view";

    const bool ok = c.psnr_db >= min_psnr_db && c.differing_fraction() <= max_differing_fraction;
    EXPECT_GE(c.psnr_db, min_psnr_db) << name;
    EXPECT_LE(c.differing_fraction(), max_differing_fraction)
        << name << ": " << c.differing_pixels << " of " << c.compared_pixels
        << " pixels differ by more than " << tolerance << "/255 (max " << c.max_difference << ")";
    std::printf("[ compare  ] %-44s PSNR %7.2f dB  >2/255: %zu px (%.3f %%)  max %3d  band %zu px\n",
                name.c_str(), c.psnr_db, c.differing_pixels, 100.0 * c.differing_fraction(),
                c.max_difference, c.band_pixels);
    ::testing::Test::RecordProperty("psnr_db", std::to_string(c.psnr_db));
    ::testing::Test::RecordProperty("differing_pixels", std::to_string(c.differing_pixels));
    const char* keep = std::getenv("SUBDIVKIT_GL_KEEP_IMAGES");  // set: write passing images too
    if (!ok || (keep != nullptr && *keep != '\0')) {
        const fs::path dir = fs::path(SUBDIVKIT_GL_FAILURE_DIR);
        fs::create_directories(dir);
        const fs::path stem = dir / name;
        gl_reference::write_png(stem.string() + "_ours.png", ours);
        gl_reference::write_png(stem.string() + "_opengl.png", gl);
        gl_reference::write_png(stem.string() + "_diff.png",
                                gl_reference::difference_image(ours, gl, band));
        if (!ok)
            ADD_FAILURE() << name << ": PSNR " << c.psnr_db << " dB, " << c.differing_pixels
                          << " differing pixels, max difference " << c.max_difference
                          << "; images written to " << stem.string()
                          << "_{ours,opengl,diff}.png (diff ×16, silhouette band in blue)";
    }
}

}  // namespace

TEST(ExampleScenes, ExistAndParse) {
    const auto files = example_scenes();
    ASSERT_FALSE(files.empty()) << "no scene files in " << (source_dir() / "data" / "scenes");
    for (const auto& f : files) EXPECT_NO_THROW(scene::read_scene(f)) << f;
}

class RasterVsOpenGL : public ::testing::TestWithParam<Case> {};

TEST_P(RasterVsOpenGL, MatchesWithinPsnrAndPixelTolerance) {
    const Case& c = GetParam();
    scene::Scene s = scene::read_scene(c.scene_file);
    s.shading = c.shading;
    if (s.wireframe) {
        // The line overlay is the toolkit's own key, outside SCENE_FORMAT.md, and OpenGL's line
        // rasterization is not specified pixel for pixel: compare the filled, shaded surface
        // under the rest of the scene (its culling, ssaa, camera, lights) instead.
        s.wireframe = false;
        s.fill = true;
        ::testing::Test::RecordProperty("wireframe", "compared filled, without the overlay");
    }
    const core::MeshBuffers mesh = gl_reference::mesh_for_scene(c.scene_file.stem().string(), s);
    compare_and_report(c.name, mesh, s);
}

INSTANTIATE_TEST_SUITE_P(DataScenes, RasterVsOpenGL, ::testing::ValuesIn(example_cases()),
                         [](const auto& test_info) { return test_info.param.name; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(RasterVsOpenGL);

// Built-in scenes beyond the example files: each feature of SCENE_FORMAT.md on a sphere,
// whatever data/scenes happens to hold.
struct FeatureCase {
    const char* name;
    void (*adjust)(scene::Scene&);
    bool open_mesh = false;
};

void PrintTo(const FeatureCase& c, std::ostream* os) { *os << c.name; }

class RasterVsOpenGLFeatures
    : public ::testing::TestWithParam<std::tuple<FeatureCase, scene::Shading>> {};

TEST_P(RasterVsOpenGLFeatures, MatchesWithinPsnrAndPixelTolerance) {
    const auto& [f, mode] = GetParam();
    scene::Scene s;
    s.image.width = 256;
    s.image.height = 192;
    s.shading = mode;
    f.adjust(s);
    const core::MeshBuffers mesh =
        f.open_mesh ? gl_reference::open_bowl() : gl_reference::lecture_sphere(5);
    compare_and_report(std::string(f.name) + "_" + mode_name(mode), mesh, s);
}

namespace {
const FeatureCase feature_cases[] = {
    {"defaults", [](scene::Scene&) {}},
    {"halfway", [](scene::Scene& s) { s.specular = scene::SpecularModel::halfway; }},
    {"reflect", [](scene::Scene& s) { s.specular = scene::SpecularModel::reflect; }},
    {"gate_and_infinite_viewer",
     [](scene::Scene& s) {
         s.specular_gate = true;
         s.local_viewer = false;
         s.lights[0].position = {-2.0, 0.5, -1.0, 1.0};
         s.material.shininess = 4.0;
     }},
    {"spot_and_attenuation",
     [](scene::Scene& s) {
         s.lights[0].position = {0.5, 0.5, 2.5, 1.0};
         s.lights[0].spot_direction = {-0.2, -0.2, -1.0};
         s.lights[0].spot_cutoff = 18.0;
         s.lights[0].spot_exponent = 4.0;
         s.lights[0].attenuation = {0.5, 0.3, 0.1};
         s.lights[0].ambient = {0.3, 0.3, 0.3};
         s.attenuate_ambient = false;
     }},
    {"three_lights_ambient_emission",
     [](scene::Scene& s) {
         scene::Light red, blue;
         red.position = {-3.0, 0.0, 1.0, 0.0};
         red.diffuse = {0.9, 0.1, 0.1};
         red.specular = {0.5, 0.0, 0.0};
         blue.position = {0.0, -3.0, 2.0, 1.0};
         blue.diffuse = {0.1, 0.2, 0.9};
         s.lights.push_back(red);
         s.lights.push_back(blue);
         s.global_ambient = {0.1, 0.1, 0.2};
         s.material.ke = {0.05, 0.02, 0.0};
         s.image.background = {0.2, 0.2, 0.25};
     }},
    {"linear_interpolation_close_up",
     [](scene::Scene& s) {
         s.interpolation = scene::Interpolation::linear;
         s.camera.eye = {0.4, 0.3, 1.6};
         s.camera.fovy = 60.0;
     }},
    {"model_matrix_stretched_and_turned",
     [](scene::Scene& s) {
         s.model_matrix = glm::dmat4(1.2, 0.0, -0.35, 0.0, 0.1, 0.8, 0.0, 0.0, 0.35, 0.0, 0.9, 0.0,
                                     0.2, -0.1, 0.0, 1.0);
     }},
    {"front_culling", [](scene::Scene& s) { s.cull = scene::Cull::front; }},
    {"open_bowl_two_sided",
     [](scene::Scene& s) {
         s.cull = scene::Cull::none;
         s.two_sided = true;
         s.back_material = scene::Material{.ka = {0.2, 0.1, 0.1}, .kd = {0.9, 0.4, 0.2},
                                           .ks = {0.3, 0.3, 0.3}, .shininess = 16.0, .ke = {}};
         s.lights[0].ambient = {0.2, 0.2, 0.2};
     },
     true},
    {"open_bowl_one_sided_no_cull", [](scene::Scene& s) { s.cull = scene::Cull::none; }, true},
    {"ssaa_3", [](scene::Scene& s) { s.ssaa = 3; }},
    {"near_plane_cuts_the_sphere",
     [](scene::Scene& s) {
         // The eye 0.097 from the surface with near = 0.1: the near plane cuts a cap of radius
         // 0.077 off the sphere, a hole of ±38° in the ±45° view, showing the inside.
         s.camera.eye = {0.3096, 0.2064, 1.032};
         s.camera.target = {0.0, 0.0, 0.0};
         s.camera.fovy = 90.0;
         s.cull = scene::Cull::none;
         s.two_sided = true;
         s.back_material = scene::Material{.ka = {0.3, 0.1, 0.1}, .kd = {0.7, 0.2, 0.2},
                                           .ks = {0.2, 0.2, 0.2}, .shininess = 8.0, .ke = {}};
         s.lights[0].position = {0.5, 0.5, 0.8, 1.0};
     }},
    {"far_plane_cuts_the_sphere",
     [](scene::Scene& s) {
         s.camera.far = 3.3;
         s.cull = scene::Cull::front;  // draw the far half, which the far plane trims
         s.lights[0].position = {0.0, 0.0, -3.0, 1.0};
     }},
};
}  // namespace

INSTANTIATE_TEST_SUITE_P(
    Features, RasterVsOpenGLFeatures,
    ::testing::Combine(::testing::ValuesIn(feature_cases), ::testing::ValuesIn(all_modes)),
    [](const auto& test_info) {
        return std::string(std::get<0>(test_info.param).name) + "_" +
               mode_name(std::get<1>(test_info.param));
    });

// The criterion has teeth: small mistakes a renderer could make must fail it. Each case
// renders OpenGL with one scene and ours with a slightly wrong copy of it.
struct Mistake {
    const char* name;
    void (*wrong)(scene::Scene&);
};

void PrintTo(const Mistake& m, std::ostream* os) { *os << m.name; }

class ComparisonCatches : public ::testing::TestWithParam<Mistake> {};

TEST_P(ComparisonCatches, ASmallMistake) {
    scene::Scene right;
    right.image.width = 256;
    right.image.height = 192;
    scene::Scene wrong = right;
    GetParam().wrong(wrong);
    const core::MeshBuffers mesh = gl_reference::lecture_sphere(5);
    const auto gl = opengl().render(mesh, right);
    const auto ours = render_ours(mesh, wrong);
    const auto c = gl_reference::compare_images(ours, gl, gl_reference::silhouette_band(ours, gl),
                                                tolerance);
    EXPECT_TRUE(c.psnr_db < min_psnr_db || c.differing_fraction() > max_differing_fraction)
        << GetParam().name << ": PSNR " << c.psnr_db << " dB, " << c.differing_pixels
        << " differing pixels pass a comparison they should fail";
}

INSTANTIATE_TEST_SUITE_P(
    Mistakes, ComparisonCatches,
    ::testing::Values(
        Mistake{"shininess_32_as_40", [](scene::Scene& s) { s.material.shininess = 40.0; }},
        Mistake{"halfway_for_reflect",
                [](scene::Scene& s) { s.specular = scene::SpecularModel::halfway; }},
        Mistake{"viewer_at_infinity",
                [](scene::Scene& s) { s.local_viewer = false; }},
        Mistake{"light_moved_by_5_percent",
                [](scene::Scene& s) { s.lights[0].position = {1.05, 2.0, 3.0, 1.0}; }},
        Mistake{"kd_off_by_three_percent", [](scene::Scene& s) { s.material.kd *= 1.03; }},
        Mistake{"gouraud_for_phong", [](scene::Scene& s) { s.shading = scene::Shading::gouraud; }}),
    [](const auto& test_info) { return std::string(test_info.param.name); });
