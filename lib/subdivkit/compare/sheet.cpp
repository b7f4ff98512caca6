// Contact sheets of refined spheres, rendered with the bundled rasterizer.

#include "subdivkit/compare/sheet.h"

#include "subdivkit/compare/sweep.h"
#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/scene/scene.h"

#include <algorithm>
#include <cstring>

namespace subdivkit::compare {

raster::Image contact_sheet(const std::vector<const core::TriMesh*>& meshes, int columns,
                            int cell) {
    if (columns < 1) core::fail<core::InvalidInput>("contact_sheet: ", columns, " columns");
    if (cell < 8) core::fail<core::InvalidInput>("contact_sheet: cell size ", cell, " is below 8");
    if (meshes.empty()) core::fail<core::InvalidInput>("contact_sheet: no meshes");
    constexpr int gap = 2;
    const int n = static_cast<int>(meshes.size());
    const int rows = (n + columns - 1) / columns;
    raster::Image sheet(columns * cell + (columns + 1) * gap, rows * cell + (rows + 1) * gap,
                        {96, 96, 96});

    scene::Scene sc;
    sc.image = {cell, cell, {0.08, 0.08, 0.1}};
    sc.camera.eye = {0.9, 0.75, 3.0};
    sc.camera.fovy = 42.0;
    sc.shading = scene::Shading::phong;
    sc.material.kd = {0.55, 0.65, 0.85};
    sc.material.ks = {0.3, 0.3, 0.3};
    sc.lights = {scene::Light{}};
    sc.lights[0].position = {2.0, 3.0, 4.0, 0.0};
    sc.wireframe = true;
    sc.wireframe_color = {0.1, 0.1, 0.15};
    sc.ssaa = 2;
    for (int i = 0; i < n; ++i) {
        const core::TriMesh& mesh = *meshes[i];
        const auto normals = compute_normals(mesh, NormalMethod::area, core::unit_sphere());
        const auto buffers = core::to_indexed_buffers(mesh, normals);
        const raster::Image img = raster::render(buffers, sc);
        const int x0 = gap + (i % columns) * (cell + gap), y0 = gap + (i / columns) * (cell + gap);
        for (int y = 0; y < img.height; ++y)
            std::memcpy(sheet.at(x0, y0 + y), img.at(0, y),
                        3 * static_cast<std::size_t>(img.width));
    }
    return sheet;
}

}  // namespace subdivkit::compare
