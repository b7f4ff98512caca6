// Lights, camera and material of a glTF file as a render scene. Based on: the glTF 2.0
// specification §3.5 (nodes, TRS, cameras looking down −Z with +Y up) and KHR_lights_punctual
// (lights pointing down their node's −Z; spot cone angles in radians).
// The file is loaded and checked once (load_model), its geometry and our Phong extras come
// through read_model, and the nodes are walked by the same walk_default_scene; this file adds
// only what the rasterizer's scene needs.

#include "subdivkit/io/gltf_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf_model.h"

namespace subdivkit::io {

namespace {

namespace fs = std::filesystem;

struct Found {
    std::vector<scene::Light> lights;
    std::optional<scene::Camera> camera;
    std::vector<scene::SceneObject> objects;  // a scene export's mesh nodes
};

// tinygltf's JSON value as JSON text, for the scene reader.
nlohmann::json to_json(const tinygltf::Value& v) {
    if (v.IsBool()) return v.Get<bool>();
    if (v.IsInt()) return v.Get<int>();
    if (v.IsNumber()) return v.GetNumberAsDouble();
    if (v.IsString()) return v.Get<std::string>();
    if (v.IsArray()) {
        nlohmann::json a = nlohmann::json::array();
        for (std::size_t i = 0; i < v.ArrayLen(); ++i)
            a.push_back(to_json(v.Get(static_cast<int>(i))));
        return a;
    }
    if (v.IsObject()) {
        nlohmann::json o = nlohmann::json::object();
        for (const auto& k : v.Keys()) o[k] = to_json(v.Get(k));
        return o;
    }
    return nullptr;
}

// A scene export's exact light values (extras.subdivkit_light) over what the node gives;
// the position and directions stay the node's.
void exact_light(const tinygltf::Light& gl, scene::Light& l, const fs::path& path, int index) {
    if (!gl.extras.IsObject() || !gl.extras.Has("subdivkit_light")) return;
    nlohmann::json j = to_json(gl.extras.Get("subdivkit_light"));
    const glm::dvec4 position = l.position;
    const glm::dvec3 direction = l.spot_direction;
    try {
        const auto s =
            scene::parse_scene(nlohmann::json{{"lights", nlohmann::json::array({j})}}.dump());
        l = s.lights.at(0);
    } catch (const core::InvalidInput& e) {
        core::fail<core::IOError>("read_gltf_scene: ", path.string(), ": light ", index,
                                  " extras.subdivkit_light: ", e.what());
    }
    l.position = position;
    if (l.is_spot()) l.spot_direction = direction;
}

void visit(const tinygltf::Model& model, const fs::path& path, std::size_t index,
           const tinygltf::Node& n, const glm::dmat4& world, Found& found,
           const scene::Scene& base) {
    const glm::dvec3 origin(world * glm::dvec4(0, 0, 0, 1));
    const glm::dvec3 minus_z = glm::normalize(glm::dvec3(world * glm::dvec4(0, 0, -1, 0)));
    const auto ext = n.extensions.find("KHR_lights_punctual");
    if (ext != n.extensions.end() && ext->second.Has("light")) {
        const int li = ext->second.Get("light").GetNumberAsInt();
        if (li < 0 || static_cast<std::size_t>(li) >= model.lights.size())
            core::fail<core::IOError>("read_gltf_scene: ", path.string(), ": node ", index,
                                      " refers to light ", li, " of ", model.lights.size());
        const auto& gl = model.lights[static_cast<std::size_t>(li)];
        const bool exported = gl.extras.IsObject() && gl.extras.Has("subdivkit_light");
        scene::Light l;
        glm::dvec3 color(1.0);
        if (gl.color.size() == 3) color = {gl.color[0], gl.color[1], gl.color[2]};
        l.diffuse = l.specular = color * gl.intensity;
        l.ambient = glm::dvec3(0.0);
        if (gl.type == "directional") {
            l.position = glm::dvec4(-minus_z, 0.0);
        } else {
            l.position = glm::dvec4(origin, 1.0);
            if (gl.type == "spot") {
                l.spot_direction = minus_z;
                if (!exported) l.spot_cutoff = std::min(90.0, glm::degrees(gl.spot.outerConeAngle));
            }
        }
        if (exported) exact_light(gl, l, path, li);
        found.lights.push_back(l);
    }
    if (!found.camera && n.camera >= 0) {
        if (static_cast<std::size_t>(n.camera) >= model.cameras.size())
            core::fail<core::IOError>("read_gltf_scene: ", path.string(), ": node ", index,
                                      " refers to camera ", n.camera, " of ", model.cameras.size());
        const auto& cam = model.cameras[static_cast<std::size_t>(n.camera)];
        if (cam.type == "perspective") {
            scene::Camera c = base.camera;
            c.eye = origin;
            c.target = origin + minus_z;
            c.up = glm::dvec3(world * glm::dvec4(0, 1, 0, 0));
            c.fovy = glm::degrees(cam.perspective.yfov);
            c.aspect = cam.perspective.aspectRatio > 0
                           ? std::optional<double>(cam.perspective.aspectRatio)
                           : std::nullopt;
            c.near = cam.perspective.znear;
            if (cam.perspective.zfar > 0) c.far = cam.perspective.zfar;
            found.camera = c;
        }
    }
}

void validate_or_fail(const scene::Scene& s, const std::string& p) {
    try {
        scene::validate(s);
    } catch (const core::InvalidInput& e) {
        core::fail<core::IOError>("read_gltf_scene: ", p,
                                  ": the scene it describes is not usable: ", e.what());
    }
}

// A scene export: the node's mesh as an object of its own, with its world matrix.
void add_object(const tinygltf::Model& model, const fs::path& path, std::size_t index,
                const tinygltf::Node& n, const glm::dmat4& world, Found& found,
                const scene::Scene& s) {
    if (n.mesh < 0) return;
    if (static_cast<std::size_t>(n.mesh) >= model.meshes.size())
        core::fail<core::IOError>("read_gltf_scene: ", path.string(), ": node ", index,
                                  " refers to mesh ", n.mesh, " of ", model.meshes.size());
    int material = -1;
    auto mesh = detail::read_mesh_untransformed(model, path, static_cast<std::size_t>(n.mesh),
                                                material);
    scene::SceneObject o;
    o.key_path = "objects[" + std::to_string(found.objects.size()) + "]";
    o.geometry = scene::MeshGeometry{
        path, std::make_shared<const core::MeshBuffers>(std::move(mesh.buffers))};
    o.model_matrix = world;
    o.material = s.material;
    if (material >= 0 && static_cast<std::size_t>(material) < model.materials.size()) {
        const auto& gm = model.materials[static_cast<std::size_t>(material)];
        const auto exact = detail::phong_from_extras(gm);
        o.material = exact ? *exact
                           : detail::phong_from_pbr(gm, scene::specular_model(s), s.material);
        o.back_material = detail::phong_back_from_extras(gm);
    }
    found.objects.push_back(std::move(o));
}

}  // namespace

scene::Scene read_gltf_scene(const fs::path& path, const scene::Scene& base,
                             const GltfReadOptions& opts) {
    const detail::LoadedModel loaded = detail::load_model(path, "read_gltf");
    const tinygltf::Model& model = loaded.model;
    const GltfMesh mesh = detail::read_model(model, path, true, opts);
    const std::string p = path.string();

    scene::Scene s = base;
    const bool exported = model.extras.IsObject() && model.extras.Has("subdivkit_scene");
    if (exported) {
        try {
            s = scene::parse_scene(to_json(model.extras.Get("subdivkit_scene")).dump(), base);
        } catch (const core::InvalidInput& e) {
            core::fail<core::IOError>("read_gltf_scene: ", p,
                                      ": extras.subdivkit_scene: ", e.what());
        }
        s.model_matrix = glm::dmat4(1.0);  // the nodes hold it
        s.lights.clear();                  // the file's lights, or none
    }
    Found found;
    detail::walk_default_scene(
        model, path, "read_gltf_scene",
        [&](std::size_t index, const tinygltf::Node& n, const detail::Mat4& world) {
            visit(model, path, index, n, glm::make_mat4(world.data()), found, base);
            if (exported) add_object(model, path, index, n, glm::make_mat4(world.data()), found, s);
        },
        opts.scene);
    if (found.lights.size() > scene::max_lights)
        core::fail<core::IOError>("read_gltf_scene: ", p, ": ", found.lights.size(),
                                  " lights, at most ", scene::max_lights, " are supported");
    if (!found.lights.empty()) s.lights = found.lights;
    if (found.camera) s.camera = *found.camera;

    // The first material a drawn triangle primitive uses (not the first in file order: that
    // one may belong to a mesh the scene hides): PBR values (when no Phong extras), sidedness.
    const tinygltf::Material* first = [&]() -> const tinygltf::Material* {
        for (const auto& r : mesh.primitives)
            if (r.read && r.material >= 0)
                return &model.materials[static_cast<std::size_t>(r.material)];
        return nullptr;
    }();
    if (exported) {
        s.objects = std::move(found.objects);
        validate_or_fail(s, p);
        return s;
    }
    if (mesh.material) s.material = *mesh.material;
    else if (first)
        s.material = detail::phong_from_pbr(*first, scene::specular_model(s), s.material);
    if (first && first->doubleSided) {
        s.two_sided = true;
        s.cull = scene::Cull::none;
    }
    validate_or_fail(s, p);
    return s;
}

std::vector<scene::SceneObject> gltf_material_objects(const fs::path& path, const GltfMesh& mesh,
                                                      const scene::Scene& s) {
    // Material index per triangle of the merged mesh, from the primitive reports.
    std::vector<int> order;  // materials in first-drawn order
    std::vector<int> of_triangle;
    of_triangle.reserve(mesh.buffers.triangle_count());
    for (const auto& r : mesh.primitives) {
        if (!r.read) continue;
        of_triangle.insert(of_triangle.end(), r.triangles, r.material);
        if (std::find(order.begin(), order.end(), r.material) == order.end())
            order.push_back(r.material);
    }
    if (of_triangle.size() != mesh.buffers.triangle_count())
        core::fail<core::InvalidInput>("gltf_material_objects: ", path,
                                       ": the primitive reports count ", of_triangle.size(),
                                       " triangles of ", mesh.buffers.triangle_count());
    if (order.size() < 2) return {};
    const detail::LoadedModel loaded = detail::load_model(path, "read_gltf");
    const auto& materials = loaded.model.materials;
    std::vector<scene::SceneObject> objects;
    const auto& in = mesh.buffers;
    for (const int material : order) {
        auto part = std::make_shared<core::MeshBuffers>();
        for (const auto& a : in.attributes) part->attributes.push_back({a.name, a.width, {}});
        std::vector<std::uint32_t> remap(in.vertex_count(), UINT32_MAX);
        for (std::size_t t = 0; t < of_triangle.size(); ++t) {
            if (of_triangle[t] != material) continue;
            for (std::size_t k = 0; k < 3; ++k) {
                const std::uint32_t v = in.indices[3 * t + k];
                if (remap[v] == UINT32_MAX) {
                    remap[v] = static_cast<std::uint32_t>(part->vertex_count());
                    const float* p = in.positions.data() + 3 * std::size_t{v};
                    part->positions.insert(part->positions.end(), p, p + 3);
                    if (in.has_normals()) {
                        const float* n = in.normals.data() + 3 * std::size_t{v};
                        part->normals.insert(part->normals.end(), n, n + 3);
                    }
                    for (std::size_t a = 0; a < in.attributes.size(); ++a) {
                        const auto& src = in.attributes[a];
                        const float* x = src.values.data() + v * src.width;
                        part->attributes[a].values.insert(part->attributes[a].values.end(), x,
                                                          x + src.width);
                    }
                }
                part->indices.push_back(remap[v]);
            }
        }
        scene::SceneObject o;
        o.key_path = "materials[" + std::to_string(material) + "]";
        o.geometry = scene::MeshGeometry{path, std::move(part)};
        o.material = s.material;
        o.two_sided = false;  // glTF's default material is single-sided
        if (material >= 0 && static_cast<std::size_t>(material) < materials.size()) {
            const auto& gm = materials[static_cast<std::size_t>(material)];
            const auto exact = detail::phong_from_extras(gm);
            o.material = exact ? *exact
                               : detail::phong_from_pbr(gm, scene::specular_model(s), s.material);
            o.back_material = detail::phong_back_from_extras(gm);
            o.two_sided = gm.doubleSided;
        } else if (material < 0) {
            o.key_path = "no material";
        }
        objects.push_back(std::move(o));
    }
    return objects;
}

std::optional<std::string> fit_gltf_camera_aspect(scene::Scene& s,
                                                  std::optional<double> gltf_aspect) {
    if (!gltf_aspect || !s.camera.aspect || *s.camera.aspect != *gltf_aspect) return std::nullopt;
    const double image = static_cast<double>(s.image.width) / s.image.height;
    if (std::abs(*gltf_aspect - image) <= 1e-6 * image) return std::nullopt;
    s.camera.aspect.reset();
    std::ostringstream note;
    note << "the glTF camera's aspectRatio " << *gltf_aspect << " differs from the image's "
         << s.image.width << "x" << s.image.height << " (" << image
         << "): rendered at the image's aspect with the camera's yfov, not stretched";
    return note.str();
}

}  // namespace subdivkit::io
