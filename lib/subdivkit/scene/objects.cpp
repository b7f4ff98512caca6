// Scene JSON, Part 2 (docs/SCENE_FORMAT.md "Part 2 — several objects"): `objects` with exactly
// one geometry key each, per-object materials with `kr`, and the `raytrace` keys. Every
// error names the key path, e.g. "objects[2].material.kr[1]: …".

#include "subdivkit/core/error.h"
#include "subdivkit/scene/json_read.h"
#include "subdivkit/scene/scene.h"

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

namespace subdivkit::scene::detail {

namespace {

SphereGeometry read_sphere(const json& j, const std::string& path) {
    require_object(j, path);
    check_keys(j, path, {"scheme", "base", "level", "normals", "center", "radius"});
    SphereGeometry g;
    if (j.contains("scheme")) g.scheme = text(j["scheme"], key(path, "scheme"));
    if (j.contains("base")) g.base = text(j["base"], key(path, "base"));
    if (j.contains("level")) g.level = integer(j["level"], key(path, "level"));
    if (j.contains("normals")) g.normals = text(j["normals"], key(path, "normals"));
    if (j.contains("center")) g.center = vec3(j["center"], key(path, "center"));
    if (j.contains("radius")) g.radius = number(j["radius"], key(path, "radius"));
    return g;
}

QuadGeometry read_quad(const json& j, const std::string& path) {
    if (!j.is_array() || j.size() != 4)
        bad(path, "expected four corners [[x, y, z], …], got ", type_name(j), " ", j.dump());
    QuadGeometry g;
    for (std::size_t i = 0; i < 4; ++i)
        g.corners[i] = vec3(j[i], path + "[" + std::to_string(i) + "]");
    return g;
}

BoxGeometry read_box(const json& j, const std::string& path) {
    require_object(j, path);
    check_keys(j, path, {"min", "max"});
    BoxGeometry g;
    if (j.contains("min")) g.min = vec3(j["min"], key(path, "min"));
    if (j.contains("max")) g.max = vec3(j["max"], key(path, "max"));
    return g;
}

SceneObject read_object(const json& j, const std::string& path, const Scene& top) {
    require_object(j, path);
    check_keys(j, path,
               {"sphere", "quad", "box", "mesh", "material", "back_material", "model_matrix",
                "inward", "subdivisions"});
    SceneObject o;
    o.key_path = path;
    int geometry_keys = 0;
    for (const char* g : {"sphere", "quad", "box", "mesh"}) geometry_keys += j.contains(g) ? 1 : 0;
    if (geometry_keys != 1)
        bad(path, "an object needs exactly one of sphere, quad, box, mesh; it has ", geometry_keys);
    if (j.contains("sphere")) o.geometry = read_sphere(j["sphere"], key(path, "sphere"));
    if (j.contains("quad")) o.geometry = read_quad(j["quad"], key(path, "quad"));
    if (j.contains("box")) {
        BoxGeometry box = read_box(j["box"], key(path, "box"));
        if (j.contains("inward")) box.inward = boolean(j["inward"], key(path, "inward"));
        o.geometry = box;
    } else if (j.contains("inward")) {
        bad(key(path, "inward"), "only a box object takes this key");
    }
    if (j.contains("mesh")) {
        const auto file = text(j["mesh"], key(path, "mesh"));
        if (file.empty()) bad(key(path, "mesh"), "the path is empty");
        o.geometry = MeshGeometry{std::filesystem::path(std::string(file)), nullptr};
    }
    if (j.contains("subdivisions")) {
        if (!j.contains("quad") && !j.contains("box"))
            bad(key(path, "subdivisions"), "only a quad or a box object takes this key");
        o.subdivisions = integer(j["subdivisions"], key(path, "subdivisions"));
    }
    o.material = top.material;
    if (j.contains("material")) read_material(j["material"], key(path, "material"), o.material);
    o.back_material = top.back_material;
    if (j.contains("back_material")) {
        const auto& b = j["back_material"];
        if (b.is_null()) {
            o.back_material.reset();
        } else {
            // Keys left out: the scene's back material when it has one, else the object's front.
            Material m = top.back_material.value_or(o.material);
            read_material(b, key(path, "back_material"), m);
            o.back_material = m;
        }
    }
    if (j.contains("model_matrix")) {
        const auto m = numbers<16>(j["model_matrix"], key(path, "model_matrix"));
        o.model_matrix = glm::make_mat4(m.data());  // column-major, as glTF
    }
    return o;
}

}  // namespace

void read_material(const json& j, const std::string& path, Material& out) {
    require_object(j, path);
    check_keys(j, path, {"ka", "kd", "ks", "shininess", "ke", "kr"});
    if (j.contains("ka")) out.ka = vec3(j["ka"], key(path, "ka"));
    if (j.contains("kd")) out.kd = vec3(j["kd"], key(path, "kd"));
    if (j.contains("ks")) out.ks = vec3(j["ks"], key(path, "ks"));
    if (j.contains("shininess")) out.shininess = number(j["shininess"], key(path, "shininess"));
    if (j.contains("ke")) out.ke = vec3(j["ke"], key(path, "ke"));
    if (j.contains("kr")) out.kr = vec3(j["kr"], key(path, "kr"));
}

std::vector<SceneObject> read_objects(const json& j, const std::string& path, const Scene& top) {
    if (!j.is_array()) bad(path, "expected an array of objects, got ", type_name(j));
    std::vector<SceneObject> out;
    out.reserve(j.size());
    for (std::size_t i = 0; i < j.size(); ++i)
        out.push_back(read_object(j[i], path + "[" + std::to_string(i) + "]", top));
    return out;
}

void read_raytrace(const json& j, const std::string& path, RaytraceOptions& out) {
    require_object(j, path);
    check_keys(j, path, {"shadows", "max_depth"});
    if (j.contains("shadows")) out.shadows = boolean(j["shadows"], key(path, "shadows"));
    if (j.contains("max_depth")) out.max_depth = integer(j["max_depth"], key(path, "max_depth"));
}

void read_radiosity(const json& j, const std::string& path, RadiosityOptions& out) {
    require_object(j, path);
    check_keys(j, path, {"tolerance", "max_iterations", "rays"});
    if (j.contains("tolerance")) out.tolerance = number(j["tolerance"], key(path, "tolerance"));
    if (j.contains("max_iterations"))
        out.max_iterations = integer(j["max_iterations"], key(path, "max_iterations"));
    if (j.contains("rays")) out.rays = integer(j["rays"], key(path, "rays"));
}

void check_object(const SceneObject& o) {
    const std::string& path = o.key_path.empty() ? std::string("objects[?]") : o.key_path;
    if (const auto* s = std::get_if<SphereGeometry>(&o.geometry)) {
        const std::string p = key(path, "sphere");
        if (s->level < 0) bad(key(p, "level"), s->level, " is negative");
        check_finite(s->center, key(p, "center"));
        if (!(s->radius > 0.0) || !std::isfinite(s->radius))
            bad(key(p, "radius"), num(s->radius), " must be finite and > 0");
    } else if (const auto* q = std::get_if<QuadGeometry>(&o.geometry)) {
        const std::string p = key(path, "quad");
        for (std::size_t i = 0; i < 4; ++i)
            check_finite(q->corners[i], p + "[" + std::to_string(i) + "]");
        // Newell's normal: zero for corners on one line or a quad folded onto itself.
        glm::dvec3 n(0.0);
        for (std::size_t i = 0; i < 4; ++i) n += glm::cross(q->corners[i], q->corners[(i + 1) % 4]);
        if (!(glm::length(n) > 0.0)) bad(p, "the four corners span no area");
    } else if (const auto* b = std::get_if<BoxGeometry>(&o.geometry)) {
        const std::string p = key(path, "box");
        check_finite(b->min, key(p, "min"));
        check_finite(b->max, key(p, "max"));
        for (int k = 0; k < 3; ++k)
            if (!(b->min[k] < b->max[k]))
                bad(key(p, "max"), vec(b->max), " is not greater than min ", vec(b->min),
                    " on every axis");
    }
    if (o.subdivisions < 1 || o.subdivisions > max_subdivisions)
        bad(key(path, "subdivisions"), o.subdivisions, " is outside [1, ", max_subdivisions, "]");
    check_material(o.material, key(path, "material"));
    if (o.back_material) check_material(*o.back_material, key(path, "back_material"));
    for (int col = 0; col < 4; ++col)
        for (int row = 0; row < 4; ++row)
            if (!std::isfinite(o.model_matrix[col][row]))
                bad(key(path, "model_matrix"), "element ", 4 * col + row, " is not finite");
    if (glm::determinant(glm::dmat3(o.model_matrix)) == 0.0)
        bad(key(path, "model_matrix"),
            "its upper 3x3 is singular, so normals cannot be transformed");
}

}  // namespace subdivkit::scene::detail
