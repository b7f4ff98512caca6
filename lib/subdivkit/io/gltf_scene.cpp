// Lights, camera and material of a glTF file as a render scene. Based on: the glTF 2.0
// specification §3.5 (nodes, TRS, cameras looking down −Z with +Y up) and KHR_lights_punctual
// (lights pointing down their node's −Z; spot cone angles in radians).
// The geometry and our Phong extras come through read_gltf_mesh (which also checks the file);
// this file adds only what the rasterizer's scene needs.

#include "subdivkit/io/gltf_scene.h"

#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <tiny_gltf.h>

namespace subdivkit::io {

namespace {

namespace fs = std::filesystem;

glm::dmat4 local_matrix(const tinygltf::Node& n) {
    if (n.matrix.size() == 16) return glm::make_mat4(n.matrix.data());
    glm::dmat4 m(1.0);
    if (n.translation.size() == 3) m = glm::translate(m, glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
    if (n.rotation.size() == 4)  // glTF stores x, y, z, w; glm's constructor takes w first
        m = m * glm::mat4_cast(glm::normalize(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2])));
    if (n.scale.size() == 3) m = glm::scale(m, glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
    return m;
}

struct Found {
    std::vector<scene::Light> lights;
    std::optional<scene::Camera> camera;
};

void walk(const tinygltf::Model& model, const fs::path& path, int index, const glm::dmat4& parent,
          std::vector<char>& visiting, Found& found, const scene::Scene& base) {
    if (index < 0 || static_cast<std::size_t>(index) >= model.nodes.size() || visiting[static_cast<std::size_t>(index)])
        core::fail<core::IOError>("read_gltf_scene: ", path.string(), ": node ", index,
                                  " does not exist or is its own ancestor");
    visiting[static_cast<std::size_t>(index)] = 1;
    const auto& n = model.nodes[static_cast<std::size_t>(index)];
    const glm::dmat4 world = parent * local_matrix(n);
    const glm::dvec3 origin(world * glm::dvec4(0, 0, 0, 1));
    const glm::dvec3 minus_z = glm::normalize(glm::dvec3(world * glm::dvec4(0, 0, -1, 0)));
    const auto ext = n.extensions.find("KHR_lights_punctual");
    if (ext != n.extensions.end() && ext->second.Has("light")) {
        const int li = ext->second.Get("light").GetNumberAsInt();
        if (li < 0 || static_cast<std::size_t>(li) >= model.lights.size())
            core::fail<core::IOError>("read_gltf_scene: ", path.string(), ": node ", index, " refers to light ", li,
                                      " of ", model.lights.size());
        const auto& gl = model.lights[static_cast<std::size_t>(li)];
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
                l.spot_cutoff = std::min(90.0, glm::degrees(gl.spot.outerConeAngle));
            }
        }
        found.lights.push_back(l);
    }
    if (!found.camera && n.camera >= 0) {
        if (static_cast<std::size_t>(n.camera) >= model.cameras.size())
            core::fail<core::IOError>("read_gltf_scene: ", path.string(), ": node ", index, " refers to camera ",
                                      n.camera, " of ", model.cameras.size());
        const auto& cam = model.cameras[static_cast<std::size_t>(n.camera)];
        if (cam.type == "perspective") {
            scene::Camera c = base.camera;
            c.eye = origin;
            c.target = origin + minus_z;
            c.up = glm::dvec3(world * glm::dvec4(0, 1, 0, 0));
            c.fovy = glm::degrees(cam.perspective.yfov);
            c.aspect = cam.perspective.aspectRatio > 0 ? std::optional<double>(cam.perspective.aspectRatio)
                                                       : std::nullopt;
            c.near = cam.perspective.znear;
            if (cam.perspective.zfar > 0) c.far = cam.perspective.zfar;
            found.camera = c;
        }
    }
    for (int child : n.children) walk(model, path, child, world, visiting, found, base);
    visiting[static_cast<std::size_t>(index)] = 0;
}

}  // namespace

scene::Scene read_gltf_scene(const fs::path& path, const scene::Scene& base) {
    const GltfMesh mesh = read_gltf_mesh(path);  // checks the file thoroughly
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*,
                             int, void*) { return true; },
                          nullptr);
    tinygltf::Model model;
    std::string err, warn;
    const std::string p = path.string();
    const bool glb = [&] {
        std::FILE* f = std::fopen(p.c_str(), "rb");
        char magic[4] = {};
        const bool is = f && std::fread(magic, 1, 4, f) == 4 && std::string(magic, 4) == "glTF";
        if (f) std::fclose(f);
        return is;
    }();
    const bool ok = glb ? loader.LoadBinaryFromFile(&model, &err, &warn, p) : loader.LoadASCIIFromFile(&model, &err, &warn, p);
    if (!ok) core::fail<core::IOError>("read_gltf_scene: ", p, ": ", err);

    scene::Scene s = base;
    Found found;
    std::vector<char> visiting(model.nodes.size(), 0);
    if (!model.scenes.empty()) {
        const int si = model.defaultScene >= 0 ? model.defaultScene : 0;
        for (int n : model.scenes.at(static_cast<std::size_t>(si)).nodes)
            walk(model, path, n, glm::dmat4(1.0), visiting, found, base);
    }
    if (found.lights.size() > scene::max_lights)
        core::fail<core::IOError>("read_gltf_scene: ", p, ": ", found.lights.size(), " lights, at most ",
                                  scene::max_lights, " are supported");
    if (!found.lights.empty()) s.lights = found.lights;
    if (found.camera) s.camera = *found.camera;

    if (mesh.material) {
        const auto& m = *mesh.material;
        s.material = {.ka = {m.ka[0], m.ka[1], m.ka[2]}, .kd = {m.kd[0], m.kd[1], m.kd[2]},
                      .ks = {m.ks[0], m.ks[1], m.ks[2]}, .shininess = m.shininess, .ke = {m.ke[0], m.ke[1], m.ke[2]}};
    }
    // The first material a triangle primitive uses: PBR values (when no Phong extras) and sidedness.
    const tinygltf::Material* first = [&]() -> const tinygltf::Material* {
        for (const auto& gm : model.meshes)
            for (const auto& prim : gm.primitives)
                if (prim.material >= 0 && static_cast<std::size_t>(prim.material) < model.materials.size())
                    return &model.materials[static_cast<std::size_t>(prim.material)];
        return nullptr;
    }();
    if (first && !mesh.material) {
        const auto& pbr = first->pbrMetallicRoughness;
        if (pbr.baseColorFactor.size() >= 3)
            s.material.kd = {pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2]};
        const double r = std::clamp(pbr.roughnessFactor, 0.05, 1.0);
        s.material.shininess = 2.0 / (r * r * r * r) - 2.0;
        if (first->emissiveFactor.size() == 3)
            s.material.ke = {first->emissiveFactor[0], first->emissiveFactor[1], first->emissiveFactor[2]};
        const auto spec = first->extensions.find("KHR_materials_specular");
        if (spec != first->extensions.end()) {
            double factor = 1.0;
            glm::dvec3 color(1.0);
            if (spec->second.Has("specularFactor")) factor = spec->second.Get("specularFactor").GetNumberAsDouble();
            if (spec->second.Has("specularColorFactor")) {
                const auto& c = spec->second.Get("specularColorFactor");
                for (int k = 0; k < 3 && k < static_cast<int>(c.ArrayLen()); ++k) color[k] = c.Get(k).GetNumberAsDouble();
            }
            s.material.ks = color * factor;
        }
    }
    if (first && first->doubleSided) {
        s.two_sided = true;
        s.cull = scene::Cull::none;
    }
    try {
        scene::validate(s);
    } catch (const core::InvalidInput& e) {
        core::fail<core::IOError>("read_gltf_scene: ", p, ": the scene it describes is not usable: ", e.what());
    }
    return s;
}

}  // namespace subdivkit::io
