// The lighting equation of docs/SCENE_FORMAT.md (the lecture's Phong model with OpenGL's
// fixed-function light parameters: attenuation 1 / (a + b·d + c·d²), spotlights with cutoff
// and exponent, global ambient, emission), specialised per light at draw time.
//
// Both the generic and the specialised evaluation compute
//     contribution = ka·La · (att·spot or 1) + (att·spot) · (kd·Ld · diffuse + ks·Ls · spec)
// with the same grouping, so a dropped term (an exact +0 added, or an exact factor 1.0) never
// changes a bit of the result.

#include "subdivkit/lighting/lighting.h"

#include <array>
#include <cmath>

namespace subdivkit::lighting {

namespace {

using glm::dvec3;

bool is_zero(const dvec3& v) { return v.x == 0.0 && v.y == 0.0 && v.z == 0.0; }

/// Everything, every time: the reference reading of the equation.
LightTerms generic_light(const PreparedLight& l, const LightingConstants& k, const dvec3& p,
                         const dvec3& n, const dvec3& v) {
    dvec3 to_light;
    double att = 1.0, spot = 1.0;
    if (l.positional) {
        const dvec3 delta = l.position - p;
        const double d = glm::length(delta);
        to_light = delta / d;
        att = 1.0 / (l.attenuation.x + l.attenuation.y * d + l.attenuation.z * d * d);
        if (l.spot) {
            const double s = glm::dot(-to_light, l.spot_direction);
            spot = s < l.cos_cutoff ? 0.0
                                    : (l.spot_exponent == 0.0 ? 1.0 : std::pow(s, l.spot_exponent));
        }
    } else {
        to_light = l.direction;
    }
    const double n_dot_l = glm::dot(n, to_light);
    const double diffuse = std::max(n_dot_l, 0.0);
    double base;
    if (k.halfway) base = std::max(glm::dot(n, glm::normalize(to_light + v)), 0.0);
    else base = std::max(glm::dot(2.0 * n_dot_l * n - to_light, v), 0.0);
    double spec = base > 0.0 ? std::pow(base, k.shininess) : 0.0;
    if (k.specular_gate && n_dot_l <= 0.0) spec = 0.0;
    const double f = att * spot;
    return {l.ka_la * (k.attenuate_ambient ? f : 1.0), f * (l.kd_ld * diffuse + l.ks_ls * spec)};
}

/// Exactly the terms one light needs, chosen at compile time.
template <bool Positional, bool Attenuated, bool Spot, bool Diffuse, bool Specular, bool Halfway,
          bool Gate, bool AttenuateAmbient>
LightTerms special_light(const PreparedLight& l, const LightingConstants& k, const dvec3& p,
                         const dvec3& n, const dvec3& v) {
    dvec3 to_light;
    double f = 1.0;
    if constexpr (Positional) {
        const dvec3 delta = l.position - p;
        const double d = glm::length(delta);
        to_light = delta / d;
        if constexpr (Attenuated)
            f = 1.0 / (l.attenuation.x + l.attenuation.y * d + l.attenuation.z * d * d);
        if constexpr (Spot) {
            const double s = glm::dot(-to_light, l.spot_direction);
            const double spot = s < l.cos_cutoff
                                    ? 0.0
                                    : (l.spot_exponent == 0.0 ? 1.0 : std::pow(s, l.spot_exponent));
            f = f * spot;
        }
    } else {
        to_light = l.direction;
    }
    const double n_dot_l = glm::dot(n, to_light);
    dvec3 lit(0.0);
    if constexpr (Diffuse) lit = l.kd_ld * std::max(n_dot_l, 0.0);
    if constexpr (Specular) {
        double base;
        if constexpr (Halfway) base = std::max(glm::dot(n, glm::normalize(to_light + v)), 0.0);
        else base = std::max(glm::dot(2.0 * n_dot_l * n - to_light, v), 0.0);
        double spec = base > 0.0 ? std::pow(base, k.shininess) : 0.0;
        if constexpr (Gate) spec = n_dot_l <= 0.0 ? 0.0 : spec;
        if constexpr (Diffuse) lit = lit + l.ks_ls * spec;
        else lit = l.ks_ls * spec;
    }
    if constexpr (Attenuated || Spot) {
        if constexpr (AttenuateAmbient) return {l.ka_la * f, f * lit};
        else return {l.ka_la * 1.0, f * lit};
    } else {
        return {l.ka_la, lit};
    }
}

// A table of all instantiations, indexed by the eight flags as bits.
template <std::size_t... I>
constexpr std::array<LightFunction, sizeof...(I)> make_table(std::index_sequence<I...>) {
    return {&special_light<(I & 1) != 0, (I & 2) != 0, (I & 4) != 0, (I & 8) != 0, (I & 16) != 0,
                           (I & 32) != 0, (I & 64) != 0, (I & 128) != 0>...};
}
constexpr auto special_table = make_table(std::make_index_sequence<256>{});

}  // namespace

LightingProgram prepare_lighting(const scene::Scene& scene, const scene::Material& m,
                                 const LightingOptions& opts) {
    LightingProgram prog;
    prog.base = m.ke + scene.global_ambient * m.ka;
    prog.constants.shininess = m.shininess;
    prog.constants.halfway = scene::specular_model(scene) == scene::SpecularModel::halfway;
    prog.constants.specular_gate = scene.specular_gate;
    prog.constants.attenuate_ambient = scene.attenuate_ambient;
    for (const auto& light : scene.lights) {
        PreparedLight l;
        l.positional = !light.is_directional();
        if (l.positional) l.position = glm::dvec3(light.position) / light.position.w;
        else l.direction = glm::normalize(glm::dvec3(light.position));
        l.attenuation = light.attenuation;
        l.attenuated = l.positional && light.attenuation != glm::dvec3(1.0, 0.0, 0.0);
        l.spot = l.positional && light.is_spot();
        l.spot_direction = glm::normalize(light.spot_direction);
        l.cos_cutoff = l.spot ? std::cos(glm::radians(light.spot_cutoff)) : -1.0;
        l.spot_exponent = light.spot_exponent;
        l.ka_la = m.ka * light.ambient;
        l.kd_ld = m.kd * light.diffuse;
        l.ks_ls = m.ks * light.specular;
        l.diffuse = !is_zero(l.kd_ld);
        l.specular = !is_zero(l.ks_ls);
        if (!opts.skip_inactive_terms) {
            prog.lights.push_back(l);
            prog.functions.push_back(&generic_light);
            continue;
        }
        if (!l.diffuse && !l.specular && is_zero(l.ka_la)) continue;  // contributes nothing
        if (!l.positional) l.attenuated = l.spot = false;
        const std::size_t index = (l.positional ? 1 : 0) | (l.attenuated ? 2 : 0) |
                                  (l.spot ? 4 : 0) | (l.diffuse ? 8 : 0) | (l.specular ? 16 : 0) |
                                  (prog.constants.halfway ? 32 : 0) |
                                  (prog.constants.specular_gate ? 64 : 0) |
                                  (prog.constants.attenuate_ambient ? 128 : 0);
        prog.lights.push_back(l);
        prog.functions.push_back(special_table[index]);
    }
    return prog;
}

}  // namespace subdivkit::lighting
