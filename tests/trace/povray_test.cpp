// A second ray tracer as the reference: POV-Ray 3.7 (Debian `povray`) renders the very
// triangles our assembly produces (mesh2 with the same normals), under the same camera and
// point light, with diffuse-only materials — where POV-Ray's model coincides with ours:
//     ours: ka·La + visibility · kd·Ld·max(N·L, 0)           (ks = 0, no attenuation)
//     POV:  pigment·ambient·ambient_light + shadow · pigment·diffuse·light·(N·L)
// with pigment = kd, diffuse 1, ambient = ka/kd (= 0.25), ambient_light = La, gamma 1, no
// anti-aliasing (one ray through each pixel centre). Pixels off silhouettes and shadow edges
// are compared; a shadowless POV-Ray light is the negative control.

#include "subdivkit/assembly/assembly.h"
#include "subdivkit/raster/image.h"
#include "subdivkit/render/scene_render.h"
#include "subdivkit/scene/scene.h"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/test_dirs.h"

namespace fs = std::filesystem;

namespace subdivkit {
namespace {

constexpr const char* diffuse_scene = R"({
  "image": {"width": 200, "height": 160, "background": [0.1, 0.2, 0.3]},
  "camera": {"eye": [0.5, 2.2, 5.5], "target": [0, -0.2, 0], "fovy": 45},
  "method": "raytrace",
  "lights": [{"position": [2.5, 5, 2, 1], "ambient": [0.6, 0.6, 0.6], "specular": [0, 0, 0]}],
  "objects": [
    {"sphere": {"level": 5, "center": [-0.6, 0, 0], "radius": 0.9},
     "material": {"ka": [0.2, 0.05, 0.05], "kd": [0.8, 0.2, 0.2], "ks": [0, 0, 0]}},
    {"box": {"min": [0.6, -1, -0.5], "max": [1.6, 0.2, 0.5]},
     "material": {"ka": [0.05, 0.175, 0.075], "kd": [0.2, 0.7, 0.3], "ks": [0, 0, 0]}},
    {"quad": [[-5, -1, 5], [5, -1, 5], [5, -1, -5], [-5, -1, -5]],
     "material": {"ka": [0.175, 0.175, 0.175], "kd": [0.7, 0.7, 0.7], "ks": [0, 0, 0]}}]})";

std::string v3(const glm::dvec3& v) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "<%.9g, %.9g, %.9g>", v.x, v.y, v.z);
    return buf;
}

/// The scene as POV-Ray source; `shadows` false makes the light shadowless (the control).
std::string to_pov(const scene::Scene& s, const std::vector<assembly::Object>& objects,
                   bool shadows) {
    std::string pov = "#version 3.7;\nglobal_settings { assumed_gamma 1.0 ambient_light rgb " +
                      v3(s.lights[0].ambient) + " max_trace_level 1 }\n";
    pov += "background { rgb " + v3(s.image.background) + " }\n";
    const double aspect = double(s.image.width) / s.image.height;
    const double angle_h = 2.0 * std::atan(std::tan(glm::radians(s.camera.fovy) / 2.0) * aspect);
    // right = −x·aspect turns POV-Ray's left-handed frame into the format's right-handed one.
    pov += "camera { perspective location " + v3(s.camera.eye) + " sky " + v3(s.camera.up) +
           " up y right -x*" + std::to_string(aspect) + " angle " +
           std::to_string(glm::degrees(angle_h)) + " look_at " + v3(s.camera.target) + " }\n";
    pov += "light_source { " + v3(glm::dvec3(s.lights[0].position)) + " color rgb " +
           v3(s.lights[0].diffuse) + (shadows ? "" : " shadowless") + " }\n";
    for (const auto& o : objects) {
        const auto& m = o.mesh;
        pov += "mesh2 {\n vertex_vectors { " + std::to_string(m.vertex_count());
        for (std::size_t i = 0; i < m.vertex_count(); ++i)
            pov += ",\n  " +
                   v3({m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]});
        pov += " }\n normal_vectors { " + std::to_string(m.vertex_count());
        for (std::size_t i = 0; i < m.vertex_count(); ++i)
            pov += ",\n  " + v3({m.normals[3 * i], m.normals[3 * i + 1], m.normals[3 * i + 2]});
        pov += " }\n face_indices { " + std::to_string(m.triangle_count());
        for (std::size_t t = 0; t < m.triangle_count(); ++t)
            pov += ",\n  <" + std::to_string(m.indices[3 * t]) + ", " +
                   std::to_string(m.indices[3 * t + 1]) + ", " +
                   std::to_string(m.indices[3 * t + 2]) + ">";
        const auto& mat = o.material;
        pov += " }\n texture { pigment { rgb " + v3(mat.kd) + " } finish { ambient " +
               v3(mat.ka / mat.kd) + " diffuse 1 specular 0 phong 0 reflection 0 } }\n}\n";
    }
    return pov;
}

raster::Image povray(const scene::Scene& s, const std::vector<assembly::Object>& objects,
                     bool shadows, const fs::path& dir) {
    const auto pov = dir / (shadows ? "scene.pov" : "shadowless.pov");
    const auto png = dir / (shadows ? "povray.png" : "povray_shadowless.png");
    std::ofstream(pov) << to_pov(s, objects, shadows);
    const std::string cmd = "povray +I'" + pov.string() + "' +O'" + png.string() + "' +W" +
                            std::to_string(s.image.width) + " +H" + std::to_string(s.image.height) +
                            " -A +FN -D -V -GA File_Gamma=1.0 Display_Gamma=1.0 > '" +
                            (dir / "povray.log").string() + "' 2>&1";
    const int status = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
        << cmd << "\n(see " << dir / "povray.log"
        << ")";
    return raster::read_png(png);
}

struct Comparison {
    int compared = 0, worst = 0;
    double mean = 0.0;
};

/// Pixels whose 8-neighbourhood in `ours` has no step above 8 levels (silhouettes, shadow
/// edges and the box's edges excluded), compared channel by channel.
Comparison compare(const raster::Image& ours, const raster::Image& ref) {
    Comparison c;
    double sum = 0.0;
    for (int y = 1; y + 1 < ours.height; ++y)
        for (int x = 1; x + 1 < ours.width; ++x) {
            bool edge = false;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    for (int k = 0; k < 3; ++k)
                        edge = edge || std::abs(int(ours.at(x + dx, y + dy)[k]) -
                                                int(ours.at(x, y)[k])) > 8;
            if (edge) continue;
            ++c.compared;
            for (int k = 0; k < 3; ++k) {
                const int d = std::abs(int(ours.at(x, y)[k]) - int(ref.at(x, y)[k]));
                c.worst = std::max(c.worst, d);
                sum += d;
            }
        }
    c.mean = c.compared ? sum / (3.0 * c.compared) : 0.0;
    return c;
}

TEST(PovRayReference, DiffuseSceneWithShadowsMatchesOffEdges) {
    const auto dir = fs::absolute(test::fresh_test_dir("povray"));
    const auto s = scene::parse_scene(diffuse_scene);
    const auto objects = assembly::assemble(s);
    const auto ours = render::render_scene(s);
    raster::write_png(dir / "ours.png", ours);
    const auto ref = povray(s, objects, true, dir);
    ASSERT_EQ(ref.width, ours.width);
    ASSERT_EQ(ref.height, ours.height);
    const auto c = compare(ours, ref);
    RecordProperty("compared", c.compared);
    RecordProperty("worst", c.worst);
    RecordProperty("mean_x1000", static_cast<int>(c.mean * 1000));
    // Achieved (Release, POV-Ray 3.7.0.10): 28 804 pixels compared, worst 1 level, and no
    // pixel of the whole image (edges included) more than 1 level apart. The bounds leave a
    // margin for POV-Ray's own float rounding only: one level off edges, 1 % of edge pixels.
    EXPECT_GT(c.compared, 20000);
    EXPECT_LE(c.worst, 1);
    EXPECT_LT(c.mean, 0.1);
    int far_apart = 0;
    for (std::size_t i = 0; i < ours.rgb.size(); ++i)
        far_apart += std::abs(int(ours.rgb[i]) - int(ref.rgb[i])) > 1;
    EXPECT_LE(far_apart, ours.width * ours.height / 100);

    // Negative control: POV-Ray without shadows differs inside our shadows.
    const auto unshadowed = compare(ours, povray(s, objects, false, dir));
    EXPECT_GT(unshadowed.worst, 60);
}

}  // namespace
}  // namespace subdivkit
