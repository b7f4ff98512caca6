// Scene JSON reading and validation, following docs/SCENE_FORMAT.md: defaults, frames, the
// camera, and the rule that an unknown key is an error. Camera matrices use GLM's OpenGL
// conventions (right-handed eye space, clip depth in [−1, 1]).

#include "subdivkit/scene/scene.h"

#include "subdivkit/core/error.h"
#include "subdivkit/scene/json_read.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

namespace subdivkit::scene {

namespace {

using namespace detail;


constexpr std::array<std::pair<std::string_view, Shading>, 4> shading_names{
    {{"flat", Shading::flat},
     {"gouraud", Shading::gouraud},
     {"phong", Shading::phong},
     {"blinn-phong", Shading::blinn_phong}}};
constexpr std::array<std::pair<std::string_view, SpecularModel>, 2> specular_names{
    {{"reflect", SpecularModel::reflect}, {"halfway", SpecularModel::halfway}}};
constexpr std::array<std::pair<std::string_view, Interpolation>, 2> interpolation_names{
    {{"perspective", Interpolation::perspective}, {"linear", Interpolation::linear}}};
constexpr std::array<std::pair<std::string_view, Cull>, 3> cull_names{
    {{"back", Cull::back}, {"front", Cull::front}, {"none", Cull::none}}};

void read_image(const json& j, const std::string& path, ImageSettings& out) {
    require_object(j, path);
    check_keys(j, path, {"width", "height", "background"});
    if (j.contains("width")) out.width = integer(j["width"], key(path, "width"));
    if (j.contains("height")) out.height = integer(j["height"], key(path, "height"));
    if (j.contains("background")) out.background = vec3(j["background"], key(path, "background"));
}

void read_camera(const json& j, const std::string& path, Camera& out) {
    require_object(j, path);
    check_keys(j, path, {"eye", "target", "up", "fovy", "aspect", "near", "far"});
    if (j.contains("eye")) out.eye = vec3(j["eye"], key(path, "eye"));
    if (j.contains("target")) out.target = vec3(j["target"], key(path, "target"));
    if (j.contains("up")) out.up = vec3(j["up"], key(path, "up"));
    if (j.contains("fovy")) out.fovy = number(j["fovy"], key(path, "fovy"));
    if (j.contains("aspect")) {
        if (j["aspect"].is_null()) out.aspect.reset();
        else out.aspect = number(j["aspect"], key(path, "aspect"));
    }
    if (j.contains("near")) out.near = number(j["near"], key(path, "near"));
    if (j.contains("far")) out.far = number(j["far"], key(path, "far"));
}

Light read_light(const json& j, const std::string& path) {
    require_object(j, path);
    check_keys(j, path,
               {"position", "ambient", "diffuse", "specular", "attenuation", "spot_direction",
                "spot_cutoff", "spot_exponent"});
    if (!j.contains("position")) bad(path, "a light needs a \"position\" [x, y, z, w]");
    Light out;
    out.position = vec4(j["position"], key(path, "position"));
    if (j.contains("ambient")) out.ambient = vec3(j["ambient"], key(path, "ambient"));
    if (j.contains("diffuse")) out.diffuse = vec3(j["diffuse"], key(path, "diffuse"));
    if (j.contains("specular")) out.specular = vec3(j["specular"], key(path, "specular"));
    if (j.contains("attenuation"))
        out.attenuation = vec3(j["attenuation"], key(path, "attenuation"));
    if (j.contains("spot_direction"))
        out.spot_direction = vec3(j["spot_direction"], key(path, "spot_direction"));
    if (j.contains("spot_cutoff"))
        out.spot_cutoff = number(j["spot_cutoff"], key(path, "spot_cutoff"));
    if (j.contains("spot_exponent"))
        out.spot_exponent = number(j["spot_exponent"], key(path, "spot_exponent"));
    return out;
}


}  // namespace

// ---- public -------------------------------------------------------------------------------------

SpecularModel specular_model(const Scene& scene) {
    if (scene.specular) return *scene.specular;
    return scene.shading == Shading::phong ? SpecularModel::reflect : SpecularModel::halfway;
}

const Material& back_material(const Scene& scene) {
    return scene.back_material ? *scene.back_material : scene.material;
}

double aspect_ratio(const Scene& scene) {
    if (scene.camera.aspect) return *scene.camera.aspect;
    return static_cast<double>(scene.image.width) / static_cast<double>(scene.image.height);
}

glm::dmat4 view_matrix(const Camera& camera) {
    return glm::lookAt(camera.eye, camera.target, camera.up);
}

glm::dmat4 projection_matrix(const Camera& camera, double aspect) {
    return glm::perspective(glm::radians(camera.fovy), aspect, camera.near, camera.far);
}

glm::dmat4 projection_matrix(const Scene& scene) {
    return projection_matrix(scene.camera, aspect_ratio(scene));
}

glm::dmat4 model_view_projection(const Scene& scene) {
    return projection_matrix(scene) * view_matrix(scene.camera) * scene.model_matrix;
}

glm::dmat3 normal_matrix(const Scene& scene) {
    return glm::transpose(glm::inverse(glm::dmat3(scene.model_matrix)));
}

void validate(const Scene& s) {
    if (s.image.width < 1 || s.image.width > max_image_side)
        bad("image.width", s.image.width, " is outside [1, ", max_image_side, "]");
    if (s.image.height < 1 || s.image.height > max_image_side)
        bad("image.height", s.image.height, " is outside [1, ", max_image_side, "]");
    check_unit_color(s.image.background, "image.background");

    const auto& c = s.camera;
    check_finite(c.eye, "camera.eye");
    check_finite(c.target, "camera.target");
    check_finite(c.up, "camera.up");
    const glm::dvec3 forward = c.target - c.eye;
    if (glm::length(forward) == 0.0) bad("camera.target", vec(c.target), " equals camera.eye");
    if (glm::length(glm::cross(forward, c.up)) <= 1e-12 * glm::length(forward) * glm::length(c.up))
        bad("camera.up", vec(c.up), " is zero or parallel to the view direction ", vec(forward));
    if (!(c.fovy > 0.0 && c.fovy < 180.0)) bad("camera.fovy", num(c.fovy), " is outside (0, 180)");
    if (c.aspect && !(*c.aspect > 0.0 && std::isfinite(*c.aspect)))
        bad("camera.aspect", num(*c.aspect), " must be > 0 (or null for width / height)");
    if (!(c.near > 0.0 && std::isfinite(c.near))) bad("camera.near", num(c.near), " must be > 0");
    if (!(c.far > c.near && std::isfinite(c.far)))
        bad("camera.far", num(c.far), " must be greater than camera.near (", num(c.near), ")");

    check_color(s.global_ambient, "global_ambient");
    for (int col = 0; col < 4; ++col)
        for (int row = 0; row < 4; ++row)
            if (!std::isfinite(s.model_matrix[col][row]))
                bad("model_matrix", "element ", 4 * col + row, " is not finite");
    if (glm::determinant(glm::dmat3(s.model_matrix)) == 0.0)
        bad("model_matrix", "its upper 3x3 is singular, so normals cannot be transformed");
    check_material(s.material, "material");
    if (s.back_material) check_material(*s.back_material, "back_material");
    if (s.lights.size() > max_lights)
        bad("lights", s.lights.size(), " lights, at most ", max_lights, " are allowed");
    for (std::size_t i = 0; i < s.lights.size(); ++i)
        check_light(s.lights[i], "lights[" + std::to_string(i) + "]");
    if (s.ssaa < 1 || s.ssaa > max_ssaa) bad("ssaa", s.ssaa, " is outside [1, ", max_ssaa, "]");
    check_unit_color(s.wireframe_color, "wireframe_color");

    if (s.method == Method::raytrace && s.shading == Shading::gouraud)
        bad("shading",
            "\"gouraud\" is not defined for method \"raytrace\" (use flat, phong or blinn-phong)");
    if (s.method == Method::raytrace && s.wireframe)
        bad("wireframe",
            "the overlay is drawn by the rasterizer only, not under method \"raytrace\"");
    if (s.raytrace.max_depth < 1 || s.raytrace.max_depth > max_trace_depth)
        bad("raytrace.max_depth", s.raytrace.max_depth, " is outside [1, ", max_trace_depth, "]");
    const auto& r = s.radiosity;
    if (!(r.tolerance > 0.0) || !std::isfinite(r.tolerance))
        bad("radiosity.tolerance", num(r.tolerance), " must be finite and > 0");
    if (r.max_iterations < 1) bad("radiosity.max_iterations", r.max_iterations, " must be ≥ 1");
    if (r.rays < 1 || r.rays > max_radiosity_rays)
        bad("radiosity.rays", r.rays, " is outside [1, ", max_radiosity_rays, "]");
    if (s.method == Method::radiosity && s.wireframe)
        bad("wireframe", "the overlay is not defined under method \"radiosity\"");
    for (const auto& object : s.objects) check_object(object);
}

Scene parse_scene(std::string_view json_text, const Scene& base) {
    json j;
    try {
        // Nesting is bounded before anything recurses over the document (dump, destruction):
        // 100 000 nested brackets must be an error, not a stack overflow.
        static constexpr int max_depth = 64;
        j = json::parse(json_text.begin(), json_text.end(),
                        [](int depth, json::parse_event_t, json&) {
                            if (depth > max_depth)
                                core::fail<core::InvalidInput>("scene JSON nests deeper than ",
                                                               max_depth, " levels");
                            return true;
                        });
    } catch (const json::exception& e) {  // syntax errors, and numbers beyond double's range
        core::fail<core::InvalidInput>("scene JSON is malformed: ", e.what());
    }
    require_object(j, "");
    check_keys(j, "", {"description",   "image",         "camera",          "shading",
                       "specular",      "specular_gate", "local_viewer",    "attenuate_ambient",
                       "interpolation", "cull",          "two_sided",       "global_ambient",
                       "model_matrix",  "material",      "back_material",   "lights",
                       "ssaa",          "wireframe",     "wireframe_color", "fill",
                       "method",        "objects",       "raytrace",        "radiosity"});
    Scene s = base;
    if (j.contains("description")) (void)text(j["description"], "description");
    if (j.contains("image")) read_image(j["image"], "image", s.image);
    if (j.contains("camera")) read_camera(j["camera"], "camera", s.camera);
    if (j.contains("shading")) s.shading = choice(j["shading"], "shading", shading_names);
    if (j.contains("specular")) {
        if (j["specular"].is_null()) s.specular.reset();
        else s.specular = choice(j["specular"], "specular", specular_names);
    }
    if (j.contains("specular_gate")) s.specular_gate = boolean(j["specular_gate"], "specular_gate");
    if (j.contains("local_viewer")) s.local_viewer = boolean(j["local_viewer"], "local_viewer");
    if (j.contains("attenuate_ambient"))
        s.attenuate_ambient = boolean(j["attenuate_ambient"], "attenuate_ambient");
    if (j.contains("interpolation"))
        s.interpolation = choice(j["interpolation"], "interpolation", interpolation_names);
    if (j.contains("cull")) s.cull = choice(j["cull"], "cull", cull_names);
    if (j.contains("two_sided")) s.two_sided = boolean(j["two_sided"], "two_sided");
    if (j.contains("global_ambient"))
        s.global_ambient = vec3(j["global_ambient"], "global_ambient");
    if (j.contains("model_matrix")) {
        const auto m = numbers<16>(j["model_matrix"], "model_matrix");
        s.model_matrix = glm::make_mat4(m.data());  // column-major, as glTF
    }
    if (j.contains("material")) read_material(j["material"], "material", s.material);
    if (j.contains("back_material")) {
        if (j["back_material"].is_null()) {
            s.back_material.reset();
        } else {
            Material m = s.back_material.value_or(Material{});
            read_material(j["back_material"], "back_material", m);
            s.back_material = m;
        }
    }
    if (j.contains("lights")) {
        const auto& arr = j["lights"];
        if (!arr.is_array()) bad("lights", "expected an array of lights, got ", type_name(arr));
        if (arr.size() > max_lights)
            bad("lights", arr.size(), " lights, at most ", max_lights, " are allowed");
        s.lights.clear();
        for (std::size_t i = 0; i < arr.size(); ++i)
            s.lights.push_back(read_light(arr[i], "lights[" + std::to_string(i) + "]"));
    }
    if (j.contains("ssaa")) s.ssaa = integer(j["ssaa"], "ssaa");
    if (j.contains("wireframe")) s.wireframe = boolean(j["wireframe"], "wireframe");
    if (j.contains("wireframe_color"))
        s.wireframe_color = vec3(j["wireframe_color"], "wireframe_color");
    if (j.contains("fill")) s.fill = boolean(j["fill"], "fill");
    if (j.contains("method")) s.method = parse_method(text(j["method"], "method"));
    if (j.contains("raytrace")) read_raytrace(j["raytrace"], "raytrace", s.raytrace);
    if (j.contains("radiosity")) read_radiosity(j["radiosity"], "radiosity", s.radiosity);
    // After the top-level materials, whose values the objects' missing keys take.
    if (j.contains("objects")) s.objects = read_objects(j["objects"], "objects", s);
    validate(s);
    return s;
}

Scene read_scene(const std::filesystem::path& path, const Scene& base) {
    std::ifstream in(path, std::ios::binary);
    if (!in) core::fail<core::IOError>(path.string(), ": cannot open the scene file");
    std::ostringstream text_stream;
    text_stream << in.rdbuf();
    if (in.bad()) core::fail<core::IOError>(path.string(), ": reading the scene file failed");
    try {
        Scene s = parse_scene(text_stream.str(), base);
        for (auto& object : s.objects)
            if (auto* mesh = std::get_if<MeshGeometry>(&object.geometry);
                mesh && mesh->path.is_relative())
                mesh->path = path.parent_path() / mesh->path;
        return s;
    } catch (const core::InvalidInput& e) {
        core::fail<core::InvalidInput>(path.string(), ": ", e.what());
    }
}

std::string_view to_string(Shading s) {
    for (const auto& [n, e] : shading_names)
        if (e == s) return n;
    return "?";
}
std::string_view to_string(SpecularModel s) {
    for (const auto& [n, e] : specular_names)
        if (e == s) return n;
    return "?";
}
std::string_view to_string(Interpolation i) {
    for (const auto& [n, e] : interpolation_names)
        if (e == i) return n;
    return "?";
}
std::string_view to_string(Cull c) {
    for (const auto& [n, e] : cull_names)
        if (e == c) return n;
    return "?";
}

std::string_view to_string(Method m) {
    return m == Method::raster ? "raster" : m == Method::raytrace ? "raytrace" : "radiosity";
}

Method parse_method(std::string_view name) {
    if (name == "raster") return Method::raster;
    if (name == "raytrace") return Method::raytrace;
    if (name == "radiosity") return Method::radiosity;
    core::fail<core::InvalidInput>("method: \"", name,
                                   "\" is not one of raster, raytrace, radiosity");
}

Shading parse_shading(std::string_view name) {
    for (const auto& [n, e] : shading_names)
        if (n == name) return e;
    core::fail<core::InvalidInput>("shading \"", name,
                                   "\" is not one of flat, gouraud, phong, blinn-phong");
}

}  // namespace subdivkit::scene
