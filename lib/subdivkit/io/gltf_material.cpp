// The lecture's Phong material as a glTF material, and back: the one place of the mapping.
//
// Based on: the glTF 2.0 specification (Khronos, 2021) §3.9 and Appendix B (BRDF: GGX/
// Trowbridge-Reitz D with alpha = roughness², Smith height-correlated visibility V, Schlick
// Fresnel; dielectric base = Lambert diffuse); KHR_materials_specular (dielectric F0 =
// min(F0(ior) · specularColorFactor, 1) · specularFactor, F90 = specularFactor);
// KHR_materials_ior (F0(ior) = ((ior − 1) / (ior + 1))², default ior 1.5); KHR_lights_punctual
// (intensities in candela / lux, so a viewer's diffuse is kd/π · E); Walter, Marschner, Li,
// Torrance, "Microfacet Models for Refraction through Rough Surfaces", EGSR 2007, §5.2 (eq. 30:
// a Blinn-Phong exponent n and a Beckmann width alpha_b with n = 2 / alpha_b² − 2).
//
// Derivation. Our local model (SCENE_FORMAT.md Part 1) gives diffuse kd·Ld·N·L and specular
// ks·Ls·(N·H)^n (halfway) or ks·Ls·(R·V)^n (reflect). A glTF viewer gives, for a light of
// intensity I, diffuse kd/π·I·N·L and specular F·D·V·I·N·L. The scene exporter writes lights
// with I = π·L, so the diffuse terms agree exactly. For the highlight:
//   size:   the highlight's half-maximum angle θh, measured between N and H: cos θh = 2^(−1/n)
//           for (N·H)^n; for (R·V)^n the angle between R and V is twice that between N and H
//           (exact in the plane of incidence), so θh = acos(2^(−1/n)) / 2. GGX's D falls to half
//           its peak where cos²θ = (1 − √2 alpha²) / (1 − alpha²), so the same θh needs
//           alpha² = sin²θh / (√2 − cos²θh), roughness = alpha^(1/2) (glTF squares it). (Walter
//           et al.'s Beckmann width sqrt(2/(n + 2)), which the mapping used before, gives a GGX
//           spot of 0.64/0.83 the radius: the "similar size" of a highlight is its half-maximum.)
//           A lobe without a half maximum (n = 0: constant) maps to alpha² = 1/√2, and every
//           alpha² ≥ 1/√2 back to n = 0.
//   peak:   at N = H with the light and eye along N, D = 1/(π alpha²), V = 1/4, F = F0 and the
//           viewer's peak is F0·π·L/(4π alpha²) = F0·L/(4 alpha²); ours is ks·L. So
//           F0 = 4·alpha²·ks per channel. (Off that axis the viewer's peak grows by 1/cos θh and
//           Schlick's F towards F90 = 1 at grazing angles; ours has neither.)
//   F0 is stored as the ior of the largest channel (capped at ior 3, F0 0.25) times
//   specularColorFactor = F0 / F0(ior) (the colour; beyond 1 only past the cap, which the
//   extension allows), specularFactor 1; ks = 0 is specularFactor 0 (no highlight at all). F0
//   itself is capped at 1: a rough (n small), strong material's highlight is then weaker in
//   the viewer than ours — the one loss of this direction.
// PBR → Phong is the inverse, with metallic blended as the specification does (F0 = mix(F0,
// base, metallic), diffuse = base·(1 − metallic)), ks capped at 1 (a smooth material's tall
// narrow peak saturates our clamped image either way) and roughness clamped to [0.05, 1].
// The Phong values themselves are kept in material.extras.phong, so our own reader gets them
// back exactly; ka and kr have no PBR counterpart and live only there.

#include "subdivkit/io/gltf_material.h"

#include "subdivkit/io/gltf_model.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace subdivkit::io {

namespace {

constexpr double kMinRoughness = 0.05;
constexpr double kMaxIorF0 = 0.25;  // ior 3

constexpr double kSqrt2 = 1.4142135623730950488;

// cos²θh of the highlight's half-maximum angle between N and H for exponent n under `model`.
double half_max_cos2(double n, scene::SpecularModel model) {
    if (!(n > 0.0)) return model == scene::SpecularModel::reflect ? 0.5 : 0.0;
    const double c = std::pow(2.0, -1.0 / n);  // cos of the half-maximum angle of the lobe
    if (model == scene::SpecularModel::halfway) return c * c;
    return (1.0 + c) / 2.0;  // cos²(θ/2), θ between R and V
}

// GGX alpha² with its half maximum at cos²θ = c2.
double ggx_alpha2(double c2) { return (1.0 - c2) / (kSqrt2 - c2); }

// The exponent whose half maximum GGX alpha² has (0 when alpha² ≥ 1/√2: no half maximum).
double exponent_of_alpha2(double a2, scene::SpecularModel model) {
    const double c2 = (1.0 - kSqrt2 * a2) / (1.0 - a2);
    if (!(c2 > 0.0)) return 0.0;
    const double cos_lobe = model == scene::SpecularModel::halfway ? std::sqrt(c2) : 2.0 * c2 - 1.0;
    if (!(cos_lobe > 0.0)) return 0.0;
    return -std::log(2.0) / std::log(cos_lobe);
}


double f0_of_ior(double ior) {
    const double r = (ior - 1.0) / (ior + 1.0);
    return r * r;
}

}  // namespace

double phong_roughness(double shininess, scene::SpecularModel model) {
    return std::sqrt(std::sqrt(ggx_alpha2(half_max_cos2(shininess, model))));
}

scene::Color pbr_f0(const PbrMaterial& m) {
    const double base = f0_of_ior(std::max(m.ior, 1.0));
    scene::Color f0;
    for (int k = 0; k < 3; ++k) {
        const double dielectric = std::min(base * m.specular_color[k], 1.0) * m.specular_factor;
        f0[k] = dielectric + (m.base_color[k] - dielectric) * m.metallic;
    }
    return f0;
}

PbrMaterial phong_to_pbr(const scene::Material& m, scene::SpecularModel model) {
    PbrMaterial out;
    out.base_color = m.kd;
    out.metallic = 0.0;
    out.roughness = phong_roughness(m.shininess, model);
    out.emissive = m.ke;
    const double a2 = ggx_alpha2(half_max_cos2(m.shininess, model));
    scene::Color f0;
    for (int k = 0; k < 3; ++k) f0[k] = std::min(4.0 * a2 * m.ks[k], 1.0);
    const double largest = std::max({f0[0], f0[1], f0[2]});
    if (!(largest > 0.0)) {
        out.specular_factor = 0.0;
        return out;
    }
    const double at_ior = std::min(largest, kMaxIorF0);
    const double s = std::sqrt(at_ior);
    out.ior = (1.0 + s) / (1.0 - s);
    const double base = f0_of_ior(out.ior);
    out.specular_color = f0 / base;
    out.specular_factor = 1.0;
    return out;
}

scene::Material pbr_to_phong(const PbrMaterial& m, scene::SpecularModel model,
                             const scene::Material& base) {
    scene::Material out = base;
    out.kd = m.base_color * (1.0 - m.metallic);
    out.ke = m.emissive;
    const double r = std::clamp(m.roughness, kMinRoughness, 1.0);
    const double a2 = r * r * r * r;
    out.shininess = exponent_of_alpha2(a2, model);
    const scene::Color f0 = pbr_f0(m);
    for (int k = 0; k < 3; ++k) out.ks[k] = std::min(f0[k] / (4.0 * a2), 1.0);
    return out;
}

namespace detail {

namespace {

tinygltf::Value vec3_value(const scene::Color& v) {
    return tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(v[0]), tinygltf::Value(v[1]),
                                                  tinygltf::Value(v[2])});
}

std::optional<scene::Color> value_vec3(const tinygltf::Value& v) {
    if (!v.IsArray() || v.ArrayLen() != 3) return std::nullopt;
    scene::Color out;
    for (int k = 0; k < 3; ++k) {
        const auto& e = v.Get(k);
        if (!e.IsNumber()) return std::nullopt;
        out[k] = e.GetNumberAsDouble();
    }
    return out;
}

double clamp01(double x) { return std::clamp(x, 0.0, 1.0); }

tinygltf::Value phong_value(const scene::Material& m) {
    return tinygltf::Value(tinygltf::Value::Object{{"ka", vec3_value(m.ka)},
                                                   {"kd", vec3_value(m.kd)},
                                                   {"ks", vec3_value(m.ks)},
                                                   {"shininess", tinygltf::Value(m.shininess)},
                                                   {"ke", vec3_value(m.ke)},
                                                   {"kr", vec3_value(m.kr)}});
}

std::optional<scene::Material> material_value(const tinygltf::Value& p) {
    if (!p.IsObject()) return std::nullopt;
    scene::Material out;
    const std::pair<const char*, scene::Color*> colours[] = {
        {"ka", &out.ka}, {"kd", &out.kd}, {"ks", &out.ks}, {"ke", &out.ke}};
    for (const auto& [name, dst] : colours) {
        if (!p.Has(name)) return std::nullopt;
        const auto v = value_vec3(p.Get(name));
        if (!v) return std::nullopt;
        *dst = *v;
    }
    if (!p.Has("shininess") || !p.Get("shininess").IsNumber()) return std::nullopt;
    out.shininess = p.Get("shininess").GetNumberAsDouble();
    if (p.Has("kr")) {  // written since scenes are exported; absent in older files
        const auto v = value_vec3(p.Get("kr"));
        if (!v) return std::nullopt;
        out.kr = *v;
    }
    return out;
}

}  // namespace

tinygltf::Material to_gltf_material(const scene::Material& m, scene::SpecularModel model,
                                    const std::optional<scene::Material>& back) {
    const PbrMaterial p = phong_to_pbr(m, model);
    tinygltf::Material mat;
    mat.name = "phong";
    // glTF factors are in [0, 1]; a Phong kd or ke beyond 1 is clamped here (extras keep it).
    mat.pbrMetallicRoughness.baseColorFactor = {clamp01(p.base_color[0]), clamp01(p.base_color[1]),
                                                clamp01(p.base_color[2]), 1.0};
    mat.pbrMetallicRoughness.metallicFactor = p.metallic;
    mat.pbrMetallicRoughness.roughnessFactor = p.roughness;
    mat.emissiveFactor = {clamp01(p.emissive[0]), clamp01(p.emissive[1]), clamp01(p.emissive[2])};
    mat.extensions["KHR_materials_specular"] = tinygltf::Value(tinygltf::Value::Object{
        {"specularFactor", tinygltf::Value(p.specular_factor)},
        {"specularColorFactor", vec3_value(p.specular_color)}});
    mat.extensions["KHR_materials_ior"] =
        tinygltf::Value(tinygltf::Value::Object{{"ior", tinygltf::Value(p.ior)}});
    tinygltf::Value::Object extras{{"phong", phong_value(m)}};
    if (back) {
        extras.emplace("phong_back", phong_value(*back));
        mat.doubleSided = true;
    }
    mat.extras = tinygltf::Value(std::move(extras));
    return mat;
}

std::optional<scene::Material> phong_from_extras(const tinygltf::Material& mat) {
    if (!mat.extras.IsObject() || !mat.extras.Has("phong")) return std::nullopt;
    return material_value(mat.extras.Get("phong"));
}

std::optional<scene::Material> phong_back_from_extras(const tinygltf::Material& mat) {
    if (!mat.extras.IsObject() || !mat.extras.Has("phong_back")) return std::nullopt;
    return material_value(mat.extras.Get("phong_back"));
}

PbrMaterial pbr_from_gltf(const tinygltf::Material& mat) {
    PbrMaterial out;
    const auto& pbr = mat.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() >= 3)
        out.base_color = {pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2]};
    out.metallic = pbr.metallicFactor;
    out.roughness = pbr.roughnessFactor;
    if (mat.emissiveFactor.size() == 3)
        out.emissive = {mat.emissiveFactor[0], mat.emissiveFactor[1], mat.emissiveFactor[2]};
    const auto number = [](const tinygltf::Value& obj, const char* name, double fallback) {
        return obj.Has(name) && obj.Get(name).IsNumber() ? obj.Get(name).GetNumberAsDouble()
                                                         : fallback;
    };
    if (const auto ior = mat.extensions.find("KHR_materials_ior"); ior != mat.extensions.end())
        out.ior = number(ior->second, "ior", out.ior);
    if (const auto spec = mat.extensions.find("KHR_materials_specular");
        spec != mat.extensions.end()) {
        out.specular_factor = number(spec->second, "specularFactor", out.specular_factor);
        if (spec->second.Has("specularColorFactor"))
            if (const auto c = value_vec3(spec->second.Get("specularColorFactor")))
                out.specular_color = *c;
    }
    return out;
}

scene::Material phong_from_pbr(const tinygltf::Material& mat, scene::SpecularModel model,
                               const scene::Material& base) {
    return pbr_to_phong(pbr_from_gltf(mat), model, base);
}

}  // namespace detail

}  // namespace subdivkit::io
