#pragma once
// The render scene a glTF file describes: its KHR_lights_punctual lights, its first perspective
// camera and its first material, mapped onto the lecture's model (docs/SCENE_FORMAT.md, "glTF
// scenes"). A scene file read on top of it (scene::read_scene(path, base)) overrides any key.

#include "subdivkit/io/gltf.h"
#include "subdivkit/scene/scene.h"

#include <filesystem>
#include <optional>
#include <string>

namespace subdivkit::io {

/// `base` with what the glTF file defines put in (default scene, node transforms applied):
/// - lights: every node's KHR_lights_punctual light replaces base.lights (none: base's kept);
///   position = node origin (w = 1; directional: w = 0 and xyz = the node's +Z, towards the
///   light), diffuse = specular = color · intensity, ambient 0, attenuation (1, 0, 0) (glTF's
///   physical inverse-square falloff and `range` are not reproduced), spot_direction = the
///   node's −Z, spot_cutoff = outerConeAngle in degrees, spot_exponent 0;
/// - camera: the first node with a perspective camera: eye = node origin, target = eye + node
///   −Z, up = node +Y, fovy = yfov in degrees, aspect = aspectRatio (null when absent),
///   near = znear, far = zfar (base's far when absent: infinite projections are not supported);
/// - material: our Phong extras when present, else from PBR: kd = baseColorFactor.rgb,
///   ks = KHR_materials_specular specularColorFactor · specularFactor (base's ks without the
///   extension), shininess = 2 / roughness⁴ − 2 (the inverse of what write_gltf stores),
///   ke = emissiveFactor, ka = base's; doubleSided sets two_sided and cull "none".
/// `opts` chooses the scene and strictness as for read_gltf_mesh.
/// \throw core::IOError naming the file (unreadable, more than 8 lights, a light or camera
///        index out of range); the scene is validated as scene::validate does.
scene::Scene read_gltf_scene(const std::filesystem::path& path, const scene::Scene& base = {},
                             const GltfReadOptions& opts = {});

/// A glTF camera's `aspectRatio` is the frame its author chose; an image of another aspect
/// must not be stretched to it (glTF 2.0 §3.10.2 leaves letterboxing or the viewport's aspect
/// to the client). When `s.camera.aspect` is still `gltf_aspect` (the file's; no scene file or
/// option replaced it) and differs from the image's width / height by more than 1e-6
/// relatively, the camera takes the image's aspect (null) with its vertical field of view kept,
/// and the returned note says so; otherwise `s` is unchanged and the note empty.
std::optional<std::string> fit_gltf_camera_aspect(scene::Scene& s, std::optional<double> gltf_aspect);

}  // namespace subdivkit::io
