// write_gltf_scene: a Part 2 scene (SCENE_FORMAT.md) as one glTF, for other viewers and for
// our own reader (read_gltf_scene) to render back.
//
// Based on: the glTF 2.0 specification §3.5 (nodes: a matrix must decompose to T·R·S; cameras
// look down −Z with +Y up), §3.10 (perspective cameras) and KHR_lights_punctual (lights point
// down their node's −Z; point and spot intensity in candela with inverse-square falloff,
// directional in lux; spot cones in radians, smooth between innerConeAngle and outerConeAngle).
//
// What glTF holds and what only our extras hold:
//   geometry          one mesh, one node per object; the node matrix is the object's
//                     model_matrix times the scene's (baked into the vertices when it is not a
//                     T·R·S, which glTF requires), the object's own placement is in its vertices;
//   materials         PBR + KHR_materials_specular + KHR_materials_ior for viewers (mapping in
//                     gltf_material.cpp), the Phong values (kr included) in extras.phong, a back
//                     material in extras.phong_back (the material is then doubleSided);
//   camera            exactly: eye, orientation, yfov, znear, zfar, aspectRatio when the scene
//                     fixes it;
//   lights            position and direction exactly; colour · intensity = π · diffuse (the π
//                     of a viewer's Lambert kd/π), the light's ambient and a specular colour
//                     unlike its diffuse are not representable; attenuation: glTF knows only
//                     1/d², exact for (0, 0, c) (intensity ÷ c), otherwise matched at the
//                     distance d0 from the light to the scene's bounding-box centre
//                     (intensity × d0² / (a + b·d0 + c·d0²)); a spot's cos^e falloff is glTF's
//                     smooth cone edge: inner = 0.999 · outer for e = 0 (a hard edge), else a
//                     ramp over the whole cone (inner 0). The exact values: extras.subdivkit_light;
//   everything else   (image size and background, shading, specular model and gate, viewer,
//                     ambient attenuation, interpolation, culling, two-sidedness, global
//                     ambient, ssaa, wireframe, method, raytrace) in the root
//                     extras.subdivkit_scene, as the scene file's own keys.

#include "subdivkit/io/gltf_scene.h"

#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf_model.h"

#include <algorithm>
#include <cmath>
#include <list>
#include <numbers>
#include <string>

#include <fmt/core.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

namespace subdivkit::io {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
constexpr double kPi = std::numbers::pi;

tinygltf::Value to_value(const json& j) {
    if (j.is_boolean()) return tinygltf::Value(j.get<bool>());
    if (j.is_number_integer()) return tinygltf::Value(j.get<int>());
    if (j.is_number()) return tinygltf::Value(j.get<double>());
    if (j.is_string()) return tinygltf::Value(j.get<std::string>());
    if (j.is_array()) {
        tinygltf::Value::Array a;
        for (const auto& e : j) a.push_back(to_value(e));
        return tinygltf::Value(std::move(a));
    }
    tinygltf::Value::Object o;
    for (const auto& [k, v] : j.items()) o.emplace(k, to_value(v));
    return tinygltf::Value(std::move(o));
}

json vec(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }
json vec(const glm::dvec4& v) { return json::array({v.x, v.y, v.z, v.w}); }

// The scene's keys glTF has no place for, as the scene file writes them.
json scene_settings(const scene::Scene& s) {
    json j = {
        {"image",
         {{"width", s.image.width},
          {"height", s.image.height},
          {"background", vec(s.image.background)}}},
        {"shading", std::string(scene::to_string(s.shading))},
        {"specular_gate", s.specular_gate},
        {"local_viewer", s.local_viewer},
        {"attenuate_ambient", s.attenuate_ambient},
        {"interpolation", std::string(scene::to_string(s.interpolation))},
        {"cull", std::string(scene::to_string(s.cull))},
        {"two_sided", s.two_sided},
        {"global_ambient", vec(s.global_ambient)},
        {"ssaa", s.ssaa},
        {"wireframe", s.wireframe},
        {"wireframe_color", vec(s.wireframe_color)},
        {"fill", s.fill},
        {"method", std::string(scene::to_string(s.method))},
        {"raytrace", {{"shadows", s.raytrace.shadows}, {"max_depth", s.raytrace.max_depth}}},
    };
    if (s.specular) j["specular"] = std::string(scene::to_string(*s.specular));
    return j;
}

// A T·R·S matrix, as glTF requires of node matrices: affine, with orthogonal non-zero columns.
bool is_trs(const glm::dmat4& m) {
    if (m[0][3] != 0.0 || m[1][3] != 0.0 || m[2][3] != 0.0 || m[3][3] != 1.0) return false;
    const glm::dvec3 c[3] = {glm::dvec3(m[0]), glm::dvec3(m[1]), glm::dvec3(m[2])};
    for (int i = 0; i < 3; ++i) {
        if (!(glm::length(c[i]) > 0.0)) return false;
        for (int k = i + 1; k < 3; ++k)
            if (std::abs(glm::dot(c[i], c[k])) > 1e-9 * glm::length(c[i]) * glm::length(c[k]))
                return false;
    }
    return true;
}

std::vector<double> matrix_values(const glm::dmat4& m) {
    const double* p = glm::value_ptr(m);
    return std::vector<double>(p, p + 16);
}

// A rigid frame whose −Z is `dir`, at `origin`.
glm::dmat4 frame_looking(const glm::dvec3& origin, const glm::dvec3& dir) {
    const glm::dvec3 z = -glm::normalize(dir);
    const glm::dvec3 helper = std::abs(z.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
    const glm::dvec3 x = glm::normalize(glm::cross(helper, z));
    const glm::dvec3 y = glm::cross(z, x);
    glm::dmat4 m(1.0);
    m[0] = glm::dvec4(x, 0.0);
    m[1] = glm::dvec4(y, 0.0);
    m[2] = glm::dvec4(z, 0.0);
    m[3] = glm::dvec4(origin, 1.0);
    return m;
}

core::MeshBuffers baked(const core::MeshBuffers& mesh, const glm::dmat4& m) {
    core::MeshBuffers out = mesh;
    const glm::dmat3 nm = glm::transpose(glm::inverse(glm::dmat3(m)));
    for (std::size_t i = 0; i + 2 < out.positions.size(); i += 3) {
        const glm::dvec4 p = m * glm::dvec4(out.positions[i], out.positions[i + 1],
                                            out.positions[i + 2], 1.0);
        for (std::size_t k = 0; k < 3; ++k)
            out.positions[i + k] = static_cast<float>(p[static_cast<int>(k)] / p.w);
    }
    for (std::size_t i = 0; i + 2 < out.normals.size(); i += 3) {
        const glm::dvec3 n =
            glm::normalize(nm * glm::dvec3(out.normals[i], out.normals[i + 1], out.normals[i + 2]));
        for (std::size_t k = 0; k < 3; ++k)
            out.normals[i + k] = static_cast<float>(n[static_cast<int>(k)]);
    }
    return out;
}

std::string fmt3(const glm::dvec3& v) { return fmt::format("({:g}, {:g}, {:g})", v.x, v.y, v.z); }

}  // namespace

std::vector<std::string> write_gltf_scene(const fs::path& path, const scene::Scene& s,
                                          const std::vector<GltfSceneObject>& objects,
                                          bool embed_buffers) {
    detail::check_path(path);
    scene::validate(s);
    if (objects.empty())
        core::fail<core::InvalidInput>("write_gltf_scene: ", path, ": the scene has no objects");
    std::vector<std::string> notes;
    const auto model_spec = scene::specular_model(s);

    detail::BinaryLayout layout;
    tinygltf::Model model = detail::empty_model();
    model.extensionsUsed = {"KHR_materials_specular", "KHR_materials_ior"};
    tinygltf::Scene root;
    std::list<core::MeshBuffers> baked_meshes;  // keeps the pieces `layout` points into alive
    glm::dvec3 lo(std::numeric_limits<double>::infinity()),
        hi(-std::numeric_limits<double>::infinity());

    for (std::size_t i = 0; i < objects.size(); ++i) {
        const auto& o = objects[i];
        const std::string name = o.name.empty() ? "objects[" + std::to_string(i) + "]" : o.name;
        const core::MeshBuffers* mesh = o.mesh;
        glm::dmat4 matrix = o.matrix;
        if (!is_trs(matrix)) {
            mesh = &baked_meshes.emplace_back(baked(*o.mesh, matrix));
            matrix = glm::dmat4(1.0);
            notes.push_back(
                name +
                ": its model matrix is not a translation-rotation-scale, so it is baked "
                "into the vertices (the node has none)");
        }
        std::uint32_t largest_index = 0;
        try {
            largest_index = detail::check_writable(*mesh, path);
        } catch (const core::InvalidInput& e) {
            core::fail<core::InvalidInput>(name, ": ", e.what());
        }
        for (std::size_t v = 0; v + 2 < mesh->positions.size(); v += 3) {
            const glm::dvec3 p(matrix * glm::dvec4(mesh->positions[v], mesh->positions[v + 1],
                                                   mesh->positions[v + 2], 1.0));
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        tinygltf::Primitive prim = detail::add_primitive(model, layout, *mesh, largest_index);
        model.materials.push_back(detail::to_gltf_material(o.material, model_spec,
                                                           o.back_material));
        model.materials.back().name = name;
        prim.material = static_cast<int>(model.materials.size() - 1);
        const scene::Material& m = o.material;
        if (std::max({m.kd.r, m.kd.g, m.kd.b, m.ke.r, m.ke.g, m.ke.b}) > 1.0)
            notes.push_back(
                name + ": kd or ke beyond 1 is clamped to 1 in the PBR fields (extras keep it)");
        if (std::max({m.kr.r, m.kr.g, m.kr.b}) > 0.0)
            notes.push_back(name + ": kr " + fmt3(m.kr) +
                            " (mirror reflection) is kept in extras only");
        tinygltf::Mesh gm;
        gm.name = name;
        gm.primitives.push_back(std::move(prim));
        model.meshes.push_back(std::move(gm));
        tinygltf::Node node;
        node.name = name;
        node.mesh = static_cast<int>(model.meshes.size() - 1);
        if (matrix != glm::dmat4(1.0)) node.matrix = matrix_values(matrix);
        model.nodes.push_back(std::move(node));
        root.nodes.push_back(static_cast<int>(model.nodes.size() - 1));
    }
    const glm::dvec3 centre = (lo + hi) / 2.0;

    // The camera: the inverse of the view matrix is a rigid frame (−Z forward, +Y up).
    tinygltf::Camera cam;
    cam.type = "perspective";
    cam.perspective.yfov = glm::radians(s.camera.fovy);
    cam.perspective.znear = s.camera.near;
    cam.perspective.zfar = s.camera.far;
    if (s.camera.aspect) cam.perspective.aspectRatio = *s.camera.aspect;
    model.cameras.push_back(cam);
    tinygltf::Node cam_node;
    cam_node.name = "camera";
    cam_node.camera = 0;
    cam_node.matrix = matrix_values(glm::inverse(scene::view_matrix(s.camera)));
    model.nodes.push_back(std::move(cam_node));
    root.nodes.push_back(static_cast<int>(model.nodes.size() - 1));

    for (std::size_t i = 0; i < s.lights.size(); ++i) {
        const scene::Light& l = s.lights[i];
        const std::string name = "lights[" + std::to_string(i) + "]";
        tinygltf::Light gl;
        gl.name = name;
        glm::dmat4 frame;
        double falloff = 1.0;
        if (l.is_directional()) {
            gl.type = "directional";
            frame = frame_looking(glm::dvec3(0.0), -glm::dvec3(l.position));
        } else {
            const glm::dvec3 at = glm::dvec3(l.position) / l.position.w;
            gl.type = l.is_spot() ? "spot" : "point";
            frame = frame_looking(at, l.is_spot() ? l.spot_direction : glm::dvec3(0, 0, -1));
            const auto& a = l.attenuation;
            if (a.x == 0.0 && a.y == 0.0) {
                falloff = 1.0 / a.z;
            } else {
                const double d0 = std::max(glm::length(centre - at), 1e-6);
                falloff = d0 * d0 / (a.x + a.y * d0 + a.z * d0 * d0);
                notes.push_back(fmt::format(
                    "{}: attenuation {} is glTF's 1/d² only at d = {:.3g} (the distance "
                    "to the scene's centre)",
                    name, fmt3(a), d0));
            }
            if (l.is_spot()) {
                const double outer = std::max(glm::radians(std::min(l.spot_cutoff, 90.0)), 1e-6);
                gl.spot.outerConeAngle = outer;
                gl.spot.innerConeAngle = l.spot_exponent == 0.0 ? 0.999 * outer : 0.0;
                if (l.spot_exponent != 0.0)
                    notes.push_back(
                        fmt::format("{}: spot_exponent {:g} becomes glTF's smooth ramp over the "
                                    "whole cone",
                                    name, l.spot_exponent));
            }
        }
        const double peak = std::max({l.diffuse.r, l.diffuse.g, l.diffuse.b});
        gl.color = {1.0, 1.0, 1.0};
        gl.intensity = 0.0;
        if (peak > 0.0) {
            gl.color = {l.diffuse.r / peak, l.diffuse.g / peak, l.diffuse.b / peak};
            gl.intensity = kPi * peak * falloff;
        }
        if (l.specular != l.diffuse)
            notes.push_back(name + ": its specular colour " + fmt3(l.specular) +
                            " differs from its diffuse; "
                            "glTF lights have one colour (the diffuse)");
        if (l.ambient != glm::dvec3(0.0))
            notes.push_back(name + ": its ambient " + fmt3(l.ambient) +
                            " has no glTF counterpart (extras)");
        gl.extras = to_value(json{{"subdivkit_light",
                                   {{"position", vec(l.position)},
                                    {"ambient", vec(l.ambient)},
                                    {"diffuse", vec(l.diffuse)},
                                    {"specular", vec(l.specular)},
                                    {"attenuation", vec(l.attenuation)},
                                    {"spot_direction", vec(l.spot_direction)},
                                    {"spot_cutoff", l.spot_cutoff},
                                    {"spot_exponent", l.spot_exponent}}}});
        model.lights.push_back(std::move(gl));
        tinygltf::Node node;
        node.name = name;
        node.matrix = matrix_values(frame);
        node.extensions["KHR_lights_punctual"] = tinygltf::Value(tinygltf::Value::Object{
            {"light", tinygltf::Value(static_cast<int>(model.lights.size() - 1))}});
        model.nodes.push_back(std::move(node));
        root.nodes.push_back(static_cast<int>(model.nodes.size() - 1));
    }
    if (s.global_ambient != glm::dvec3(0.0))
        notes.push_back("global_ambient " + fmt3(s.global_ambient) +
                        " has no glTF counterpart (extras)");
    if (s.method == scene::Method::raytrace)
        notes.push_back(
            "method raytrace (shadows, reflections) is a renderer setting: kept in extras");

    model.scenes.push_back(std::move(root));
    model.defaultScene = 0;
    model.extras = to_value(json{{"subdivkit_scene", scene_settings(s)}});
    detail::write_model(path, model, layout, embed_buffers);
    return notes;
}

}  // namespace subdivkit::io
