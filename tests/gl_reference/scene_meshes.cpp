#include "gl_reference/scene_meshes.h"

#include "subdivkit/normals/analytic.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"

#include <cmath>
#include <cstdint>
#include <vector>

namespace subdivkit::gl_reference {

core::MeshBuffers lecture_sphere(int level) {
    auto mesh = shapes::tetrahedron();
    const subdiv::SphereProjection sphere(core::unit_sphere());
    subdiv::subdivide(mesh, subdiv::Scheme::midpoint, level, sphere);
    const auto n = normals::analytic_normals(mesh, sphere);
    return core::to_indexed_buffers(mesh, n);
}

core::MeshBuffers open_bowl() {
    core::MeshBuffers b = lecture_sphere(4);
    std::vector<std::uint32_t> kept;
    kept.reserve(b.indices.size());
    const double axis[3] = {-0.48, -0.48, 0.734};
    const double axis_len = std::sqrt(0.48 * 0.48 * 2 + 0.734 * 0.734);
    for (std::size_t t = 0; t < b.triangle_count(); ++t) {
        double along = 0.0;  // the centroid's component along the cap's axis
        for (int k = 0; k < 3; ++k)
            for (int c = 0; c < 3; ++c)
                along += b.positions[3 * b.indices[3 * t + k] + c] * axis[c] / axis_len;
        if (along / 3.0 > 0.3) continue;
        for (int k = 0; k < 3; ++k) kept.push_back(b.indices[3 * t + k]);
    }
    b.indices = std::move(kept);
    return b;
}

core::MeshBuffers mesh_for_scene(std::string_view stem, const scene::Scene& scene) {
    const bool open = scene.two_sided || stem.find("open") != std::string_view::npos ||
                      stem.find("bowl") != std::string_view::npos ||
                      stem.find("two_sided") != std::string_view::npos;
    return open ? open_bowl() : lecture_sphere(5);
}

}  // namespace subdivkit::gl_reference
