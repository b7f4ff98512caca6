// The lecture's Phong material as a glTF material, and back.
//
// Based on: the glTF 2.0 specification (Khronos, 2021) §3.9 (materials) and Appendix B (BRDF:
// alpha = roughness^2); KHR_materials_specular; Walter, Marschner, Li, Torrance, "Microfacet
// Models for Refraction through Rough Surfaces", EGSR 2007, §5.2 (eq. 30: Blinn-Phong exponent
// n and Beckmann width alpha_b are related by n = 2 / alpha_b^2 - 2).
//
// Phong -> glTF (write_gltf). The Phong values themselves are kept in material.extras.phong, so
// our own reader gets them back exactly; the PBR fields are for every other viewer:
//   baseColorFactor     = (kd, 1)
//   metallicFactor      = 0                 a Phong material is a dielectric with a highlight
//   roughnessFactor     = (2 / (n + 2))^(1/4)
//                         Walter et al. give the Beckmann width alpha_b = sqrt(2 / (n + 2)) for
//                         a Blinn-Phong exponent n; glTF squares its roughness to get alpha, so
//                         roughness = sqrt(alpha_b). n = 0 gives 1, n = 32 gives 0.49,
//                         n = 1000 gives 0.21.
//   KHR_materials_specular.specularColorFactor = ks, specularFactor = 1
//   emissiveFactor      = ke
//   ka has no PBR counterpart (ambient light comes from the environment) and lives only in
//   extras.
//
// glTF -> Phong (read_gltf_scene, for a material without our extras): the inverse of the
// above, kd = baseColorFactor.rgb, shininess = 2 / roughness^4 - 2 (roughness clamped to
// [0.05, 1]), ks = specularColorFactor · specularFactor, ke = emissiveFactor, ka unchanged.

#include "subdivkit/io/gltf_model.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace subdivkit::io {

double phong_roughness(double shininess) {
    return std::sqrt(std::sqrt(2.0 / (std::max(shininess, 0.0) + 2.0)));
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

}  // namespace

tinygltf::Material to_gltf_material(const scene::Material& m) {
    tinygltf::Material mat;
    mat.name = "phong";
    mat.pbrMetallicRoughness.baseColorFactor = {m.kd[0], m.kd[1], m.kd[2], 1.0};
    mat.pbrMetallicRoughness.metallicFactor = 0.0;
    mat.pbrMetallicRoughness.roughnessFactor = phong_roughness(m.shininess);
    mat.emissiveFactor = {m.ke[0], m.ke[1], m.ke[2]};
    mat.extensions["KHR_materials_specular"] = tinygltf::Value(tinygltf::Value::Object{
        {"specularFactor", tinygltf::Value(1.0)}, {"specularColorFactor", vec3_value(m.ks)}});
    mat.extras = tinygltf::Value(tinygltf::Value::Object{
        {"phong", tinygltf::Value(tinygltf::Value::Object{{"ka", vec3_value(m.ka)},
                                                          {"kd", vec3_value(m.kd)},
                                                          {"ks", vec3_value(m.ks)},
                                                          {"shininess", tinygltf::Value(m.shininess)},
                                                          {"ke", vec3_value(m.ke)}})}});
    return mat;
}

std::optional<scene::Material> phong_from_extras(const tinygltf::Material& mat) {
    if (!mat.extras.IsObject() || !mat.extras.Has("phong")) return std::nullopt;
    const auto& p = mat.extras.Get("phong");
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
    return out;
}

scene::Material phong_from_pbr(const tinygltf::Material& mat, const scene::Material& base) {
    scene::Material out = base;
    const auto& pbr = mat.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() >= 3)
        out.kd = {pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2]};
    const double r = std::clamp(pbr.roughnessFactor, 0.05, 1.0);
    out.shininess = 2.0 / (r * r * r * r) - 2.0;
    if (mat.emissiveFactor.size() == 3)
        out.ke = {mat.emissiveFactor[0], mat.emissiveFactor[1], mat.emissiveFactor[2]};
    const auto spec = mat.extensions.find("KHR_materials_specular");
    if (spec != mat.extensions.end()) {
        double factor = 1.0;
        scene::Color color(1.0);
        if (spec->second.Has("specularFactor"))
            factor = spec->second.Get("specularFactor").GetNumberAsDouble();
        if (spec->second.Has("specularColorFactor")) {
            const auto& c = spec->second.Get("specularColorFactor");
            for (int k = 0; k < 3 && k < static_cast<int>(c.ArrayLen()); ++k)
                color[k] = c.Get(k).GetNumberAsDouble();
        }
        out.ks = color * factor;
    }
    return out;
}

}  // namespace detail

}  // namespace subdivkit::io
