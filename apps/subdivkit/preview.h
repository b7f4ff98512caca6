#pragma once
// Rendering a mesh to PNG from the command line: shared by `render`, `sphere --preview` and
// `sheet`. Prints nothing; the commands print.

#include "subdivkit/core/buffers.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/scene/scene.h"

#include <optional>
#include <string>

namespace subdivkit::cli {

/// What the command line may override in a scene (empty: keep the scene's value).
struct SceneOverrides {
    std::optional<std::string> shading;  // flat | gouraud | phong | blinn-phong
    std::optional<std::string> size;     // "WxH"
    std::optional<int> ssaa;
    bool wireframe = false;  // set: turn the overlay on
};

/// `base` (e.g. the scene a glTF file describes), then the scene file's keys (none when
/// `scene_path` is empty), then the overrides.
/// \throw core::InvalidInput for a malformed override; core::IOError for an unreadable file.
scene::Scene load_scene(const std::string& scene_path, const SceneOverrides& overrides,
                        const scene::Scene& base = {});

/// The scene of `sphere --preview` without --preview-scene: SCENE_FORMAT.md's defaults (which
/// stay as they are) on a slate background, (0.3, 0.3, 0.35), with the lecture's light ambient
/// 0.2. With the defaults' black background the unlit half of the sphere is black on black and
/// its outline reads as an egg; here the whole outline shows.
scene::Scene default_preview_scene();

/// Renders and writes the PNG; returns the stage times.
raster::RenderStats write_preview(const core::MeshBuffers& mesh, const scene::Scene& scene,
                                  const std::string& png_path, int threads = 0);

}  // namespace subdivkit::cli
