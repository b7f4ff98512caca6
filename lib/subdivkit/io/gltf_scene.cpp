// Lights, camera and material of a glTF file as a render scene. Based on: the glTF 2.0
// specification §3.5 (nodes, TRS, cameras looking down −Z with +Y up) and KHR_lights_punctual
// (lights pointing down their node's −Z; spot cone angles in radians).
// The file is loaded and checked once (load_model), its geometry and our Phong extras come
// through read_model, and the nodes are walked by the same walk_default_scene; this file adds
// only what the rasterizer's scene needs.

#include "subdivkit/io/gltf_scene.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf_model.h"

namespace subdivkit::io {

namespace {

namespace fs = std::filesystem;

struct Found {
    std::vector<scene::Light> lights;
    std::optional<scene::Camera> camera;
};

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

}  // namespace

scene::Scene read_gltf_scene(const fs::path& path, const scene::Scene& base,
                             const GltfReadOptions& opts) {
    const detail::LoadedModel loaded = detail::load_model(path, "read_gltf");
    const tinygltf::Model& model = loaded.model;
    const GltfMesh mesh = detail::read_model(model, path, true, opts);
    const std::string p = path.string();

    scene::Scene s = base;
    Found found;
    detail::walk_default_scene(
        model, path, "read_gltf_scene",
        [&](std::size_t index, const tinygltf::Node& n, const detail::Mat4& world) {
            visit(model, path, index, n, glm::make_mat4(world.data()), found, base);
        },
        opts.scene);
    if (found.lights.size() > scene::max_lights)
        core::fail<core::IOError>("read_gltf_scene: ", p, ": ", found.lights.size(),
                                  " lights, at most ", scene::max_lights, " are supported");
    if (!found.lights.empty()) s.lights = found.lights;
    if (found.camera) s.camera = *found.camera;

    // The first material a triangle primitive uses: PBR values (when no Phong extras) and sidedness.
    const tinygltf::Material* first = [&]() -> const tinygltf::Material* {
        for (const auto& gm : model.meshes)
            for (const auto& prim : gm.primitives)
                if (prim.material >= 0 &&
                    static_cast<std::size_t>(prim.material) < model.materials.size())
                    return &model.materials[static_cast<std::size_t>(prim.material)];
        return nullptr;
    }();
    if (mesh.material) s.material = *mesh.material;
    else if (first) s.material = detail::phong_from_pbr(*first, s.material);
    if (first && first->doubleSided) {
        s.two_sided = true;
        s.cull = scene::Cull::none;
    }
    try {
        scene::validate(s);
    } catch (const core::InvalidInput& e) {
        core::fail<core::IOError>("read_gltf_scene: ", p,
                                  ": the scene it describes is not usable: ", e.what());
    }
    return s;
}

std::optional<std::string> fit_gltf_camera_aspect(scene::Scene& s, std::optional<double> gltf_aspect) {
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
