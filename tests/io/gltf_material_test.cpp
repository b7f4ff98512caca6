// The Phong <-> glTF PBR mapping (io/gltf_material.h) against an independent evaluation of the
// glTF BRDF (specification Appendix B, as three.js implements it: GGX D, Smith height-correlated
// V, Schlick F) and of our Phong lobe, sampled numerically here, not taken from the mapping's
// closed forms.

#include "subdivkit/io/gltf_material.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace subdivkit {
namespace {

using scene::SpecularModel;
constexpr double kPi = std::numbers::pi;

// glTF's specular lobe for a light of intensity `intensity` along the normal-plane direction
// making angle `theta_l` with N, viewed at `theta_v` (both in the same plane), F0 given.
double gltf_specular(double roughness, double f0, double theta_l, double theta_v,
                     double intensity) {
    const double a = roughness * roughness, a2 = a * a;
    const double nl = std::cos(theta_l), nv = std::cos(theta_v);
    const double th = (theta_l + theta_v) / 2.0;  // H bisects L and V in the plane
    const double nh = std::cos(th), vh = std::cos((theta_l - theta_v) / 2.0);
    const double dd = nh * nh * (a2 - 1.0) + 1.0;
    const double d = a2 / (kPi * dd * dd);
    const double v = 0.5 / (nl * std::sqrt(nv * nv * (1 - a2) + a2) +
                            nv * std::sqrt(nl * nl * (1 - a2) + a2));
    const double f = f0 + (1.0 - f0) * std::pow(1.0 - vh, 5.0);
    return f * d * v * intensity * nl;
}

// Our specular term for the same configuration, light of radiance 1.
double phong_specular(double ks, double n, SpecularModel model, double theta_l, double theta_v) {
    if (model == SpecularModel::halfway)
        return ks * std::pow(std::cos((theta_l + theta_v) / 2.0), n);
    return ks * std::pow(std::cos(theta_l + theta_v), n);  // R at −theta_l, V at theta_v
}

// The angle between N and H where `lobe(θh)` first drops to half of lobe(0), by bisection.
template <class Lobe>
double half_max_angle(const Lobe& lobe) {
    const double peak = lobe(0.0);
    double lo = 0.0, hi = kPi / 2 - 1e-9;
    for (int i = 0; i < 200; ++i) {
        const double mid = (lo + hi) / 2;
        (lobe(mid) > peak / 2 ? lo : hi) = mid;
    }
    return lo;
}

double max3(const scene::Color& c) { return std::max({c[0], c[1], c[2]}); }

TEST(PbrMapping, HighlightPeakOfTheViewerEqualsOurs) {
    // Light and eye along the normal: the viewer's peak (light intensity π·L) is ks·L.
    for (const auto model : {SpecularModel::reflect, SpecularModel::halfway})
        for (const double n : {8.0, 32.0, 100.0, 1000.0}) {
            const scene::Material m{.kd = {0.6, 0.3, 0.2}, .ks = {0.5, 0.4, 0.2}, .shininess = n};
            const auto p = io::phong_to_pbr(m, model);
            const auto f0 = io::pbr_f0(p);
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(gltf_specular(p.roughness, f0[k], 0.0, 0.0, kPi), m.ks[k],
                            1e-9 * m.ks[k])
                    << "n " << n << " channel " << k;
            EXPECT_EQ(p.metallic, 0.0);
            EXPECT_EQ(p.base_color, m.kd);
        }
}

TEST(PbrMapping, HighlightHasOurHalfMaximumSize) {
    // The half-maximum angle (between N and H) of the GGX lobe the viewer draws against that
    // of our lobe, both found numerically; the eye along N and the light swept (in-plane).
    for (const auto model : {SpecularModel::reflect, SpecularModel::halfway})
        for (const double n : {2.0, 8.0, 32.0, 100.0, 1000.0}) {
            const double r = io::phong_roughness(n, model);
            const double ours = half_max_angle([&](double th) {
                return phong_specular(1.0, n, model, 2 * th, 0.0);
            });
            // D alone: the viewer's V, F and N·L vary slowly over the lobe of a smooth material.
            const double a2 = std::pow(r, 4.0);
            const double theirs = half_max_angle([&](double th) {
                const double c = std::cos(th), dd = c * c * (a2 - 1) + 1;
                return a2 / (kPi * dd * dd);
            });
            EXPECT_NEAR(theirs, ours, 1e-6 * ours) << "n " << n;
            // The old mapping (Walter's Beckmann width, sqrt(2 / (n + 2)) = alpha) was 20 % narrower:
            // a negative control that the comparison above can fail.
            if (model == SpecularModel::halfway && n >= 8) {
                const double a_old2 = 2.0 / (n + 2.0);
                const double old = half_max_angle([&](double th) {
                    const double c = std::cos(th), dd = c * c * (a_old2 - 1) + 1;
                    return a_old2 / (kPi * dd * dd);
                });
                EXPECT_LT(old, 0.85 * ours) << "n " << n;
            }
        }
}

TEST(PbrMapping, PhongToPbrToPhongKeepsTheMaterial) {
    for (const auto model : {SpecularModel::reflect, SpecularModel::halfway})
        for (const double n : {16.0, 32.0, 128.0, 5000.0})
            for (const scene::Color ks : {scene::Color{0.5, 0.5, 0.5}, scene::Color{0.9, 0.2, 0.0},
                                          scene::Color{0.0, 0.0, 0.0}}) {
                const scene::Material m{.ka = {0.3, 0.2, 0.1},
                                        .kd = {0.7, 0.1, 0.4},
                                        .ks = ks,
                                        .shininess = n,
                                        .ke = {0.05, 0.0, 0.1},
                                        .kr = {0.2, 0.2, 0.2}};
                const auto p = io::phong_to_pbr(m, model);
                ASSERT_LT(max3(io::pbr_f0(p)), 1.0) << "a case of the F0 cap, tested below";
                // A ks of 0 has no highlight at all (specularFactor 0) and no exponent to keep.
                const auto back = io::pbr_to_phong(p, model, m);
                for (int k = 0; k < 3; ++k) {
                    EXPECT_NEAR(back.kd[k], m.kd[k], 1e-12);
                    EXPECT_NEAR(back.ks[k], m.ks[k], 1e-9) << "n " << n;
                    EXPECT_EQ(back.ke[k], m.ke[k]);
                    EXPECT_EQ(back.ka[k], m.ka[k]);
                    EXPECT_EQ(back.kr[k], m.kr[k]);
                }
                if (max3(ks) > 0) {
                    EXPECT_NEAR(back.shininess, n, 1e-7 * n) << "n " << n;
                }
            }
}

TEST(PbrMapping, StrongRoughHighlightIsCappedAtF0One) {
    // n = 1, ks = 1 (halfway) needs F0 = 4·alpha² > 1: capped, the documented loss.
    const scene::Material m{.ks = {1.0, 1.0, 1.0}, .shininess = 1.0};
    const auto p = io::phong_to_pbr(m, SpecularModel::halfway);
    EXPECT_NEAR(max3(io::pbr_f0(p)), 1.0, 1e-12);
    const auto back = io::pbr_to_phong(p, SpecularModel::halfway);
    EXPECT_LT(back.ks[0], 0.5);
    EXPECT_NEAR(back.shininess, 1.0, 1e-9);
    // ior stays at its cap (3) and the colour factor carries the rest, beyond 1.
    EXPECT_NEAR(p.ior, 3.0, 1e-12);
    EXPECT_GT(p.specular_color[0], 1.0);
}

TEST(PbrMapping, RoughnessOneDoesNotLightEveryPixel) {
    // glTF's defaults for a dielectric (roughness 1, ior 1.5, no specular extension): the
    // viewer's specular head-on is F0/4 · L = 0.01 · L; ours must be that, not 0.5.
    io::PbrMaterial p;
    p.base_color = {0.8, 0.0, 0.0};
    p.metallic = 0.0;
    const auto m = io::pbr_to_phong(p, SpecularModel::reflect);
    EXPECT_EQ(m.shininess, 0.0);
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(m.ks[k], gltf_specular(1.0, 0.04, 0.0, 0.0, kPi), 1e-12);
        EXPECT_NEAR(m.ks[k], 0.01, 1e-12);
    }
    EXPECT_EQ(m.kd, (scene::Color{0.8, 0.0, 0.0}));
    // A metal: F0 is its base colour and it has no diffuse.
    p.metallic = 1.0;
    p.roughness = 0.5;
    const auto metal = io::pbr_to_phong(p, SpecularModel::halfway);
    EXPECT_EQ(metal.kd, (scene::Color{0.0, 0.0, 0.0}));
    EXPECT_NEAR(metal.ks[0], std::min(gltf_specular(0.5, 0.8, 0.0, 0.0, kPi), 1.0), 1e-12);
    EXPECT_EQ(metal.ks[1], 0.0);
}

}  // namespace
}  // namespace subdivkit
