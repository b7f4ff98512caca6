// Golden images: small renders kept in data/golden/, compared with a stated tolerance so that a
// change of the rasterizer's output is seen. They are regenerated only on request:
//   SUBDIVKIT_UPDATE_GOLDEN=1 ctest -R Golden      (then review and commit the PNGs)
// Tolerance: every channel within 2 levels of 255, and at most 1% of the pixels differing at all
// (room for a different compiler's last-bit rounding at a few pixels, not for a visible change).

#include "subdivkit/core/buffers.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/raster/image.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/scene/scene.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"

#include "support/test_dirs.h"
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace subdivkit {
namespace {

core::MeshBuffers sphere(int level) {
    auto mesh = shapes::make_solid(shapes::Base::tetrahedron);
    const subdiv::SphereProjection projection(core::Sphere{{0, 0, 0}, 1.0});
    subdiv::subdivide(mesh, subdiv::Scheme::midpoint, level, projection);
    return core::to_indexed_buffers(mesh, normals::analytic_normals(mesh, projection));
}

struct GoldenCase {
    std::string name;     // data/golden/<name>.png
    std::string scene;    // data/scenes/<scene>
    std::string shading;  // overrides the scene's
    int level;
};

class Golden : public testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, RenderMatchesTheStoredImage) {
    const auto& c = GetParam();
    auto s = scene::read_scene(test::source_dir() / "data" / "scenes" / c.scene);
    s.image.width = s.image.height = 64;
    if (!c.shading.empty()) s.shading = scene::parse_shading(c.shading);
    const auto image = raster::render(sphere(c.level), s);
    const auto path = test::source_dir() / "data" / "golden" / (c.name + ".png");
    if (std::getenv("SUBDIVKIT_UPDATE_GOLDEN")) {
        raster::write_png(path, image);
        GTEST_SKIP() << "regenerated " << path;
    }
    ASSERT_TRUE(std::filesystem::exists(path))
        << path << " is missing (SUBDIVKIT_UPDATE_GOLDEN=1 makes it)";
    const auto golden = raster::read_png(path);
    ASSERT_EQ(golden.width, image.width);
    ASSERT_EQ(golden.height, image.height);
    int worst = 0;
    std::size_t differing = 0;
    for (std::size_t i = 0; i < image.rgb.size(); i += 3) {
        int d = 0;
        for (int k = 0; k < 3; ++k)
            d = std::max(d, std::abs(int{image.rgb[i + k]} - int{golden.rgb[i + k]}));
        worst = std::max(worst, d);
        differing += d > 0;
    }
    EXPECT_LE(worst, 2) << c.name;
    EXPECT_LE(differing, image.rgb.size() / 3 / 100) << c.name;
}

INSTANTIATE_TEST_SUITE_P(
    Spheres, Golden,
    testing::Values(GoldenCase{"sphere_l3_flat", "white_point_light.json", "flat", 3},
                    GoldenCase{"sphere_l3_gouraud", "white_point_light.json", "gouraud", 3},
                    GoldenCase{"sphere_l3_phong", "white_point_light.json", "phong", 3},
                    GoldenCase{"sphere_l4_spotlight", "spotlight.json", "", 4},
                    GoldenCase{"sphere_l4_several_lights", "several_lights.json", "", 4},
                    GoldenCase{"tetrahedron_wireframe", "wireframe.json", "", 0}),
    [](const testing::TestParamInfo<GoldenCase>& p) { return p.param.name; });

}  // namespace
}  // namespace subdivkit
