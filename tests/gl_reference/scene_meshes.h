#pragma once
// The meshes the comparison scenes are drawn with, built by the toolkit's own pipeline
// (shapes → subdiv → normals → buffers), so OpenGL and the rasterizer get identical buffers.

#include "subdivkit/core/buffers.h"
#include "subdivkit/scene/scene.h"

#include <string_view>

namespace subdivkit::gl_reference {

/// The lecture's sphere: the tetrahedron, `level` midpoint 1→4 splits onto the unit sphere,
/// analytic normals, indexed buffers.
core::MeshBuffers lecture_sphere(int level = 5);

/// An open mesh for two-sided lighting: a level-4 lecture sphere without the cap of triangles
/// whose centroid lies more than 0.3 along the axis (−0.48, −0.48, 0.734)/‖·‖, which leans
/// from the default camera's +z towards the lower left; from there the inside shows through
/// the opening as back faces and the outside, upper right (towards the default light), as
/// front faces. Normals are the sphere's outward ones.
core::MeshBuffers open_bowl();

/// The mesh an example scene file is meant for: the open bowl for two-sided scenes and for
/// files whose name says "open", "bowl" or "two_sided"; the level-5 lecture sphere otherwise.
core::MeshBuffers mesh_for_scene(std::string_view scene_stem, const scene::Scene& scene);

}  // namespace subdivkit::gl_reference
