#pragma once
// The render scene a glTF file describes: its KHR_lights_punctual lights, its first perspective
// camera and its first drawn material (and the others, per primitive), mapped onto the lecture's model (docs/SCENE_FORMAT.md, "glTF
// scenes"). A scene file read on top of it (scene::read_scene(path, base)) overrides any key.

#include "subdivkit/core/buffers.h"
#include "subdivkit/io/gltf.h"
#include "subdivkit/scene/scene.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace subdivkit::io {

/// `base` with what the glTF file defines put in. A file write_gltf_scene wrote (its root
/// extras hold `subdivkit_scene`) is read back as that scene: its settings from those extras,
/// one object per mesh node (the node's mesh untransformed as an in-memory `mesh` geometry,
/// the node's world matrix as the object's model_matrix, the Phong material and back material
/// from the material's extras), the camera from the camera node, every light from its node
/// with its exact values from extras.subdivkit_light; `objects` is empty for any other file.
/// Otherwise, (default scene, node transforms applied):
/// - lights: every node's KHR_lights_punctual light replaces base.lights (none: base's kept);
///   position = node origin (w = 1; directional: w = 0 and xyz = the node's +Z, towards the
///   light), diffuse = specular = color · intensity, ambient 0, attenuation (1, 0, 0) (glTF's
///   physical inverse-square falloff and `range` are not reproduced), spot_direction = the
///   node's −Z, spot_cutoff = outerConeAngle in degrees, spot_exponent 0;
/// - camera: the first node with a perspective camera: eye = node origin, target = eye + node
///   −Z, up = node +Y, fovy = yfov in degrees, aspect = aspectRatio (null when absent),
///   near = znear, far = zfar (base's far when absent: infinite projections are not supported);
/// - material: the first drawn primitive's; our Phong extras when present, else from PBR: kd = baseColorFactor.rgb,
///   ks = KHR_materials_specular specularColorFactor · specularFactor (base's ks without the
///   extension), shininess = 2 / roughness⁴ − 2 (the inverse of what write_gltf stores),
///   ke = emissiveFactor, ka = base's; doubleSided sets two_sided and cull "none".
/// `opts` chooses the scene and strictness as for read_gltf_mesh.
/// \throw core::IOError naming the file (unreadable, more than 8 lights, a light or camera
///        index out of range); the scene is validated as scene::validate does.
scene::Scene read_gltf_scene(const std::filesystem::path& path, const scene::Scene& base = {},
                             const GltfReadOptions& opts = {});

/// `mesh` (read_gltf_mesh of `path`) split by the material its primitives use: one object
/// per material, in the order the scene first draws them, each holding its triangles in world
/// space (only the vertices they use; normals and attributes kept) and its material mapped as
/// read_gltf_scene maps the first one (Phong extras, else from PBR over `s.material`, under
/// `s`'s specular model); triangles without a material get `s.material`. Each object's
/// `two_sided` is its material's doubleSided (false without a material), so every draw has its
/// own sidedness. Empty when every drawn primitive has the same material (the merged mesh,
/// `s.material` and read_gltf_scene's sidedness say it all).
/// Rendered as scene objects, each is one draw with its own material.
/// \throw core::IOError as read_gltf_mesh does for `path`.
std::vector<scene::SceneObject> gltf_material_objects(const std::filesystem::path& path,
                                                      const GltfMesh& mesh, const scene::Scene& s);

/// One object of a scene to export: its mesh (not owned; must outlive the call) in the space
/// of its node, the node's matrix, its materials.
struct GltfSceneObject {
    const core::MeshBuffers* mesh = nullptr;
    glm::dmat4 matrix{1.0};
    scene::Material material;
    std::optional<scene::Material> back_material;
    std::string name;  // "objects[2]": node, mesh and material name
};

/// Writes `scene` with `objects` as one glTF 2.0 file (.glb, or .gltf with a sidecar .bin
/// unless `embed_buffers`), written whole or not at all as write_gltf does: a node per object
/// (mesh, material, matrix), the camera, KHR_lights_punctual lights, PBR materials for other
/// viewers, and in extras everything glTF cannot hold (the list is in gltf_scene_export.cpp).
/// Returns one line per thing the glTF fields only approximate (exact in extras), e.g.
/// "lights[0]: attenuation (1, 0, 0) is glTF's 1/d² only at d = 3.2 …".
/// \throw core::InvalidInput for an invalid scene, no objects, an unknown extension, an object
///        whose mesh write_gltf would refuse (named); core::IOError when writing fails.
std::vector<std::string> write_gltf_scene(const std::filesystem::path& path,
                                          const scene::Scene& scene,
                                          const std::vector<GltfSceneObject>& objects,
                                          bool embed_buffers = false);
/// A glTF camera's `aspectRatio` is the frame its author chose; an image of another aspect
/// must not be stretched to it (glTF 2.0 §3.10.2 leaves letterboxing or the viewport's aspect
/// to the client). When `s.camera.aspect` is still `gltf_aspect` (the file's; no scene file or
/// option replaced it) and differs from the image's width / height by more than 1e-6
/// relatively, the camera takes the image's aspect (null) with its vertical field of view kept,
/// and the returned note says so; otherwise `s` is unchanged and the note empty.
std::optional<std::string> fit_gltf_camera_aspect(scene::Scene& s,
                                                  std::optional<double> gltf_aspect);

}  // namespace subdivkit::io
