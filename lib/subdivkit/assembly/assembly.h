#pragma once
// Scene assembly (docs/SCENE_FORMAT.md, Part 2 "Objects"): every object of a scene turned into
// a world-space triangle mesh with its own materials, ready for any method (several raster
// draws, the ray tracer). Spheres come from the subdivision pipeline, quads and boxes from
// grids, meshes from glTF files.

#include "subdivkit/core/buffers.h"
#include "subdivkit/scene/scene.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace subdivkit::assembly {

/// One object in world space.
struct Object {
    /// Positions after the object's placement, its model_matrix and the scene's model_matrix;
    /// normals (unit, by the inverse transpose) or none (shaded with face normals).
    core::MeshBuffers mesh;
    scene::Material material;
    std::optional<scene::Material> back_material;  // the front material when empty
    /// The surface cannot shadow itself where its facets face the light: a sphere, an outward
    /// box, a quad. (A glTF mesh or an inward box is never assumed convex.)
    bool convex = false;
    std::string key_path;           // "objects[2]", or "model" for the command-line mesh
    std::optional<bool> two_sided;  // scene::SceneObject::two_sided
};

struct AssemblyOptions {
    /// Triangles the whole scene may hold; a sphere level beyond it is an error before anything
    /// is allocated (2^24 triangles: about 1 GB of world-space buffers and acceleration structure).
    std::uint64_t max_triangles = std::uint64_t{1} << 24;
};

/// `scene.objects` in order, then `model` (the command-line mesh, when given) as one more
/// object with the top-level material, back material and model matrix.
/// \throw core::InvalidInput naming the object's key path: an unknown sphere scheme, base or
///        normals name, a level over the triangle budget, a mesh file that cannot be read
///        (its IOError message included), a quad or box of zero area after the transforms.
std::vector<Object> assemble(const scene::Scene& scene, const core::MeshBuffers* model = nullptr,
                             const AssemblyOptions& opts = {});

/// The world-space mesh of one object (as assemble() builds it), for tests and tools.
Object assemble_object(const scene::SceneObject& object, const scene::Scene& scene,
                       const AssemblyOptions& opts = {});

}  // namespace subdivkit::assembly
