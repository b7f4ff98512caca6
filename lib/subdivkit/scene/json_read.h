#pragma once
// Reading scene JSON values: types, finiteness and ranges checked, errors naming the key path
// ("lights[1].spot_cutoff: 95 is outside [0, 90] or 180"). Internal to the scene module: shared
// by the Part 1 reader (scene.cpp) and the Part 2 object reader (objects.cpp).

#include "subdivkit/core/error.h"
#include "subdivkit/scene/scene.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>

#include <nlohmann/json.hpp>

namespace subdivkit::scene::detail {

using json = nlohmann::json;

/// Shortest text that reads back as `x` (95, not 95.000000000000000).
inline std::string num(double x) {
    std::array<char, 64> buf{};
    const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), x);
    return std::string(buf.data(), r.ptr);
}

template <int N>
inline std::string vec(const glm::vec<N, double>& v) {
    std::string out(1, '[');
    for (int k = 0; k < N; ++k) {
        if (k > 0) out.append(", ");
        out.append(num(v[k]));
    }
    out.push_back(']');
    return out;
}

inline std::string key(const std::string& parent, std::string_view name) {
    return parent.empty() ? std::string(name) : parent + "." + std::string(name);
}

template <class... Parts>
[[noreturn]] void bad(const std::string& path, Parts&&... parts) {
    core::fail<core::InvalidInput>(path, ": ", std::forward<Parts>(parts)...);
}

// ---- JSON → values, checking types and finiteness ---------------------------------------------

inline std::string type_name(const json& v) {
    if (v.is_null()) return "null";
    if (v.is_boolean()) return "a boolean";
    if (v.is_number()) return "a number";
    if (v.is_string()) return "a string";
    if (v.is_array()) return "an array";
    return "an object";
}

inline void require_object(const json& v, const std::string& path) {
    if (!v.is_object())
        bad(path.empty() ? std::string("scene") : path, "expected an object, got ", type_name(v));
}

inline void check_keys(const json& obj, const std::string& path,
                       std::initializer_list<std::string_view> allowed) {
    for (const auto& [k, v] : obj.items()) {
        if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
        std::string list;
        for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        bad(key(path, k), "unknown key (", path.empty() ? "top level" : path, " accepts: ", list,
            ")");
    }
}

inline double number(const json& v, const std::string& path) {
    if (!v.is_number()) bad(path, "expected a number, got ", type_name(v), " ", v.dump());
    const double x = v.get<double>();
    if (!std::isfinite(x)) bad(path, v.dump(), " is not a finite number");
    return x;
}

inline int integer(const json& v, const std::string& path) {
    if (!v.is_number_integer()) bad(path, "expected an integer, got ", type_name(v), " ", v.dump());
    const auto x = v.get<long long>();
    if (x < -1'000'000'000LL || x > 1'000'000'000LL) bad(path, x, " is out of range");
    return static_cast<int>(x);
}

inline bool boolean(const json& v, const std::string& path) {
    if (!v.is_boolean()) bad(path, "expected true or false, got ", type_name(v), " ", v.dump());
    return v.get<bool>();
}

template <std::size_t N>
std::array<double, N> numbers(const json& v, const std::string& path) {
    if (!v.is_array() || v.size() != N)
        bad(path, "expected an array of ", N, " numbers, got ", type_name(v), " ", v.dump());
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = number(v[i], path + "[" + std::to_string(i) + "]");
    return out;
}

inline glm::dvec3 vec3(const json& v, const std::string& path) {
    const auto a = numbers<3>(v, path);
    return {a[0], a[1], a[2]};
}

inline glm::dvec4 vec4(const json& v, const std::string& path) {
    const auto a = numbers<4>(v, path);
    return {a[0], a[1], a[2], a[3]};
}

inline std::string_view text(const json& v, const std::string& path) {
    if (!v.is_string()) bad(path, "expected a string, got ", type_name(v), " ", v.dump());
    return v.get_ref<const std::string&>();
}

template <class E, std::size_t N>
E choice(const json& v, const std::string& path,
         const std::array<std::pair<std::string_view, E>, N>& names) {
    const auto s = text(v, path);
    std::string list;
    for (const auto& [n, e] : names) {
        if (n == s) return e;
        list += (list.empty() ? "" : ", ") + std::string(n);
    }
    bad(path, "\"", s, "\" is not one of ", list);
}

// ---- value checks, shared by parse_scene and validate -----------------------------------------

inline void check_color(const Color& c, const std::string& path) {
    for (int k = 0; k < 3; ++k)
        if (!std::isfinite(c[k]) || c[k] < 0.0) bad(path, vec(c), " must be finite and >= 0");
}

inline void check_unit_color(const Color& c, const std::string& path) {
    for (int k = 0; k < 3; ++k)
        if (!(c[k] >= 0.0 && c[k] <= 1.0)) bad(path, vec(c), " has a component outside [0, 1]");
}

inline void check_finite(const glm::dvec3& v, const std::string& path) {
    for (int k = 0; k < 3; ++k)
        if (!std::isfinite(v[k])) bad(path, vec(v), " is not finite");
}

inline void check_material(const Material& m, const std::string& path) {
    check_color(m.ka, key(path, "ka"));
    check_color(m.kd, key(path, "kd"));
    check_color(m.ks, key(path, "ks"));
    check_color(m.ke, key(path, "ke"));
    check_unit_color(m.kr, key(path, "kr"));
    if (!std::isfinite(m.shininess) || m.shininess < 0.0)
        bad(key(path, "shininess"), num(m.shininess), " must be finite and >= 0");
}

inline void check_light(const Light& l, const std::string& path) {
    const auto& p = l.position;
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(p.w))
        bad(key(path, "position"), vec(p), " is not finite");
    if (p.w == 0.0 && p.x == 0.0 && p.y == 0.0 && p.z == 0.0)
        bad(key(path, "position"), vec(p),
            ": a directional light (w = 0) needs a non-zero direction");
    check_color(l.ambient, key(path, "ambient"));
    check_color(l.diffuse, key(path, "diffuse"));
    check_color(l.specular, key(path, "specular"));
    const auto& a = l.attenuation;
    check_color(a, key(path, "attenuation"));
    if (a.x + a.y + a.z <= 0.0)
        bad(key(path, "attenuation"), vec(a), " is zero: 1 / (a + b·d + c·d²) is undefined");
    check_finite(l.spot_direction, key(path, "spot_direction"));
    if (glm::length(l.spot_direction) == 0.0)
        bad(key(path, "spot_direction"), vec(l.spot_direction), " has zero length");
    if (!(l.spot_cutoff >= 0.0 && l.spot_cutoff <= 90.0) && l.spot_cutoff != 180.0)
        bad(key(path, "spot_cutoff"), num(l.spot_cutoff), " is outside [0, 90] or 180");
    if (!std::isfinite(l.spot_exponent) || l.spot_exponent < 0.0)
        bad(key(path, "spot_exponent"), num(l.spot_exponent), " must be finite and >= 0");
}

// ---- Part 2 (objects.cpp) -----------------------------------------------------------------------

/// Reads a material's keys over `out` (Part 1's keys plus `kr`).
void read_material(const json& j, const std::string& path, Material& out);

/// Reads `objects`; keys an object's materials leave out come from `top`'s.
std::vector<SceneObject> read_objects(const json& j, const std::string& path, const Scene& top);

/// Reads `raytrace` over `out`.
void read_raytrace(const json& j, const std::string& path, RaytraceOptions& out);
/// The `radiosity` object: tolerance, max_iterations, and the toolkit's `rays`.
void read_radiosity(const json& j, const std::string& path, RadiosityOptions& out);

/// The value checks of one object, as validate() applies them.
void check_object(const SceneObject& object);

}  // namespace subdivkit::scene::detail
