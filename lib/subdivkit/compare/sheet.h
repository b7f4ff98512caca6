#pragma once

#include "subdivkit/core/mesh.h"
#include "subdivkit/raster/image.h"

#include <vector>

namespace subdivkit::compare {

/// A contact sheet: one cell per mesh, laid out row by row in `columns` columns, each a
/// `cell`×`cell`-pixel render by the toolkit's rasterizer (Phong shading with the mesh's
/// area-weighted normals — the sphere's analytic ones would hide the facets — one light, the
/// wireframe drawn over it, camera on +z looking at the unit sphere's centre, 2×2 SSAA), with a
/// 2-pixel grey gap between cells. An empty slot stays background.
/// \throw core::InvalidInput for columns < 1, cell < 8, or no meshes.
raster::Image contact_sheet(const std::vector<const core::TriMesh*>& meshes, int columns,
                            int cell = 160);

}  // namespace subdivkit::compare
