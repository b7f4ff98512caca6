// Scene export: objects assembled in their placement space, the model matrices left to the
// glTF nodes (io/gltf_scene_export.cpp says what glTF holds and what only our extras do).

#include "subdivkit/render/scene_export.h"

#include "subdivkit/assembly/assembly.h"
#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf_scene.h"

#include <list>

namespace subdivkit::render {

std::vector<std::string> export_gltf(const std::filesystem::path& path, const scene::Scene& scene,
                                     const core::MeshBuffers* model, bool embed_buffers) {
    scene::validate(scene);
    if (!model && scene.objects.empty())
        core::fail<core::InvalidInput>(
            "export: nothing to export (no model and no \"objects\" in the scene)");
    scene::Scene placement_only = scene;
    placement_only.model_matrix = glm::dmat4(1.0);
    std::list<assembly::Object> assembled;  // the meshes io::GltfSceneObject points to
    std::vector<io::GltfSceneObject> objects;
    std::uint64_t left = assembly::AssemblyOptions{}.max_triangles;
    for (const auto& o : scene.objects) {
        scene::SceneObject local = o;
        local.model_matrix = glm::dmat4(1.0);
        const auto& a = assembled.emplace_back(assembly::assemble_object(local, placement_only,
                                                                         {.max_triangles = left}));
        left -= a.mesh.triangle_count();
        objects.push_back({&a.mesh, scene.model_matrix * o.model_matrix, a.material,
                           a.back_material, a.key_path});
    }
    if (model) {
        if (model->triangle_count() > left)
            core::fail<core::InvalidInput>("model: the command-line mesh's ",
                                           model->triangle_count(),
                                           " triangles are over the scene's remaining budget of ",
                                           left);
        objects.push_back({model, scene.model_matrix, scene.material, scene.back_material,
                           "model"});
    }
    return io::write_gltf_scene(path, scene, objects, embed_buffers);
}

}  // namespace subdivkit::render
