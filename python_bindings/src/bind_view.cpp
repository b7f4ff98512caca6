// subdivkit._core: adaptive_sphere(), a sphere refined for one camera (view::adaptive_sphere),
// with analytic normals, as `subdivkit sphere --adaptive` makes it.

#include "bindings.h"

#include "subdivkit/core/error.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/scene/scene.h"
#include "subdivkit/view/sphere_view.h"

#include <pybind11/stl.h>

#include <cmath>
#include <optional>

namespace subdivkit::python {

namespace {

py::tuple adaptive_sphere(const py::object& scene_arg, double max_pixel_error,
                          std::optional<double> interior_pixel_error, double radius, int max_level,
                          std::optional<double> interior_shading_error, double grazing_band_px) {
    const auto s = make_scene(scene_arg, scene::Scene{});
    if (!(radius > 0.0) || !std::isfinite(radius))
        core::fail<core::InvalidInput>("adaptive_sphere: radius ", radius,
                                       " is not a positive number");
    if (!(grazing_band_px >= 0.0) || !std::isfinite(grazing_band_px))
        core::fail<core::InvalidInput>("adaptive_sphere: grazing_band_px ", grazing_band_px,
                                       " is not a number of pixels >= 0");
    const core::Sphere sphere{{0, 0, 0}, radius};
    view::AdaptiveSphere a;
    std::vector<core::Vec3> normals;
    {
        py::gil_scoped_release release;
        a = view::adaptive_sphere(s, {.base = shapes::Base::icosahedron,
                                      .sphere = sphere,
                                      .target = {.max_pixel_error = max_pixel_error,
                                                 .interior_pixel_error = interior_pixel_error,
                                                 .interior_shading_error = interior_shading_error,
                                                 .max_normal_angle_deg = {}},
                                      .max_level = max_level,
                                      .match_uniform = grazing_band_px > 0.0,
                                      .grazing_band_px = grazing_band_px > 0.0 ? grazing_band_px
                                                                               : 3.0});
        normals = normals::analytic_normals(a.mesh, subdiv::SphereProjection(sphere));
    }
    py::dict stats;
    stats["selected"] = a.stats.selected;
    stats["forced"] = a.stats.forced;
    stats["green"] = a.stats.green;
    stats["deepest"] = a.stats.deepest;
    stats["worst_pixel_error"] = a.error.worst_pixel_error;
    stats["worst_silhouette_pixel_error"] = a.error.worst_silhouette_pixel_error;
    stats["worst_shading_error"] = a.error.worst_shading_error;
    stats["visible_faces"] = a.error.visible_faces;
    return py::make_tuple(Mesh(std::move(a.mesh), std::move(normals)), stats);
}

}  // namespace

void bind_view(py::module_& m) {
    m.def("adaptive_sphere", &adaptive_sphere, py::arg("scene"), py::arg("max_pixel_error") = 0.5,
          py::arg("interior_pixel_error") = py::none(), py::arg("radius") = 1.0,
          py::arg("max_level") = 12, py::arg("interior_shading_error") = py::none(),
          py::arg("grazing_band_px") = 3.0);
}

}  // namespace subdivkit::python
