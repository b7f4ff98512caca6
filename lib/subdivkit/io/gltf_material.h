#pragma once
// The lecture's Phong material and glTF's metallic-roughness PBR material (with
// KHR_materials_specular and KHR_materials_ior), both directions, in one place. The derivation
// is in gltf_material.cpp; in short, both directions match the highlight's peak radiance and
// lobe width of a light along the normal, and glTF's diffuse (kd/π under a light of intensity
// π·L) to ours (kd·L):
//   roughness   GGX with the highlight's half-maximum angle of (N·H)^n (halfway) or (R·V)^n
//               (reflect: half the R-V angle between N and H), glTF alpha = roughness²;
//   F0          = 4 · alpha² · ks per channel (the GGX/Smith peak F0·L / (4 alpha²) equal to ks·L),
//               stored as KHR_materials_ior (the largest channel) × specularColorFactor (the
//               colour, beyond 1 only when F0 exceeds what the ior cap gives).

#include "subdivkit/scene/scene.h"

namespace subdivkit::io {

/// The glTF fields of one material that the mapping uses (core PBR plus the two extensions).
struct PbrMaterial {
    scene::Color base_color{1.0, 1.0, 1.0};  // baseColorFactor.rgb
    double metallic = 1.0;                   // glTF's defaults
    double roughness = 1.0;
    scene::Color emissive{0.0, 0.0, 0.0};
    double ior = 1.5;                            // KHR_materials_ior
    scene::Color specular_color{1.0, 1.0, 1.0};  // KHR_materials_specular.specularColorFactor
    double specular_factor = 1.0;                // KHR_materials_specular.specularFactor
};

/// The dielectric F0 per channel the glTF BRDF gives `m`, metallic blend included:
/// mix(min(((ior − 1)/(ior + 1))² · specular_color, 1) · specular_factor, base_color, metallic).
scene::Color pbr_f0(const PbrMaterial& m);

/// Phong → PBR for a viewer: metallic 0, base colour kd, emissive ke, roughness and F0 as above
/// (F0 capped at 1 per channel: the only loss, for very rough strong highlights). ka and kr
/// have no PBR counterpart.
PbrMaterial phong_to_pbr(const scene::Material& m, scene::SpecularModel model);

/// PBR → Phong, the inverse: kd = base_color · (1 − metallic), ks = F0 / (4 alpha²) (capped at
/// 1 per channel: a very smooth material's sharp peak saturates either way), shininess from
/// the roughness (clamped to [0.05, 1]; 0 from roughness (1/√2)^(1/2) ≈ 0.917 up, where GGX
/// has no half maximum), ke = emissive; ka and kr from `base`. Roughness 1 gives ks = F0 / 4
/// (0.01 for the default dielectric), not a strong highlight on every pixel.
scene::Material pbr_to_phong(const PbrMaterial& m, scene::SpecularModel model,
                             const scene::Material& base = {});

/// The glTF roughness for a Phong exponent under `model` (the mapping above).
double phong_roughness(double shininess, scene::SpecularModel model);

}  // namespace subdivkit::io
