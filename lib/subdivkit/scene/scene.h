#pragma once
// The render scene: everything an image depends on besides the mesh, mirroring
// docs/SCENE_FORMAT.md key for key. Defaults are the format's defaults, so `Scene{}` is the
// scene of an empty JSON object `{}`.

#include <glm/glm.hpp>

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace subdivkit::scene {

/// Colours are linear RGB; reflectivities and light colours are ≥ 0 (not capped at 1).
using Color = glm::dvec3;

struct Image {
    int width = 512;   // pixels, 1 … max_image_side
    int height = 512;  // pixels, 1 … max_image_side
    Color background{0.0, 0.0, 0.0};  // each in [0, 1]
};

/// lookAt(eye, target, up) and a perspective projection, OpenGL conventions.
struct Camera {
    glm::dvec3 eye{0.0, 0.0, 3.0};
    glm::dvec3 target{0.0, 0.0, 0.0};
    glm::dvec3 up{0.0, 1.0, 0.0};
    double fovy = 45.0;            // vertical field of view, degrees, in (0, 180)
    std::optional<double> aspect;  // width / height; the image's when empty
    double near = 0.1;             // > 0
    double far = 100.0;            // > near
};

enum class Shading { flat, gouraud, phong, blinn_phong };
enum class SpecularModel { reflect, halfway };
enum class Interpolation { perspective, linear };
enum class Cull { back, front, none };

/// The lecture's material: ambient, diffuse, specular reflectivity, shininess, emission.
struct Material {
    Color ka{0.1, 0.1, 0.1};
    Color kd{0.8, 0.8, 0.8};
    Color ks{0.5, 0.5, 0.5};
    double shininess = 32.0;  // ≥ 0
    Color ke{0.0, 0.0, 0.0};
};

/// A light as in the lecture: w = 0 directional (xyz points towards the light), else a point
/// light at xyz / w, a spotlight when `spot_cutoff` < 180.
struct Light {
    glm::dvec4 position{1.0, 2.0, 3.0, 1.0};  // world space; required in a scene file
    Color ambient{0.0, 0.0, 0.0};
    Color diffuse{1.0, 1.0, 1.0};
    Color specular{1.0, 1.0, 1.0};
    glm::dvec3 attenuation{1.0, 0.0, 0.0};  // a, b, c of 1 / (a + b·d + c·d²); each ≥ 0, a + b + c > 0
    glm::dvec3 spot_direction{0.0, 0.0, -1.0};  // world space, non-zero
    double spot_cutoff = 180.0;                  // degrees: [0, 90] or exactly 180 (no spot)
    double spot_exponent = 0.0;                  // ≥ 0

    bool is_directional() const { return position.w == 0.0; }
    bool is_spot() const { return spot_cutoff < 180.0; }
};

inline constexpr std::size_t max_lights = 8;
inline constexpr int max_image_side = 16384;
inline constexpr int max_ssaa = 8;

struct Scene {
    Image image;
    Camera camera;
    Shading shading = Shading::phong;
    /// Empty: `reflect` under phong, `halfway` otherwise (see specular_model()).
    std::optional<SpecularModel> specular;
    bool specular_gate = false;
    bool local_viewer = true;
    bool attenuate_ambient = true;
    Interpolation interpolation = Interpolation::perspective;
    Cull cull = Cull::back;
    bool two_sided = false;
    Color global_ambient{0.0, 0.0, 0.0};
    glm::dmat4 model_matrix{1.0};  // applied to positions (and, inverse-transposed, normals)
    Material material;
    std::optional<Material> back_material;  // the front material when empty
    std::vector<Light> lights{Light{}};      // at most max_lights

    // The toolkit's own keys; their defaults leave the image as SCENE_FORMAT.md defines it.
    int ssaa = 1;             // "ssaa": samples per pixel side (ssaa² per pixel), 1 … max_ssaa
    bool wireframe = false;   // "wireframe": draw the triangle edges over the shaded image
    bool fill = true;         // "fill": false draws no triangles (with wireframe: the lecture's
                              // line drawing of the mesh, hidden edges included)
    Color wireframe_color{1.0, 1.0, 1.0};  // "wireframe_color"
};

/// The specular base actually used: the explicit `specular`, else reflect for phong and
/// halfway for every other shading mode.
SpecularModel specular_model(const Scene& scene);
/// The material lighting back faces when `two_sided`.
const Material& back_material(const Scene& scene);

/// width / height unless the camera fixes it.
double aspect_ratio(const Scene& scene);
/// World → eye: glm::lookAt(eye, target, up).
glm::dmat4 view_matrix(const Camera& camera);
/// Eye → clip: glm::perspective(radians(fovy), aspect, near, far), OpenGL's [−1, 1] depth.
glm::dmat4 projection_matrix(const Camera& camera, double aspect);
/// projection_matrix(scene.camera, aspect_ratio(scene)).
glm::dmat4 projection_matrix(const Scene& scene);
/// projection · view · model: object (mesh) space → clip space.
glm::dmat4 model_view_projection(const Scene& scene);
/// Inverse transpose of the model matrix's upper 3×3: object normals → world normals.
glm::dmat3 normal_matrix(const Scene& scene);

/// Parses a scene from JSON text. Keys present override `base` (so a scene from a glTF file
/// can be the base and the scene file wins); a present `lights` array replaces the base's
/// lights whole. Every value is checked.
/// \throw core::InvalidInput naming the key path and the value, e.g.
///        "lights[1].spot_cutoff: 95 is outside [0, 90] or 180", for malformed JSON, an
///        unknown key, a wrong type, a non-finite number, a value out of range, more than
///        eight lights or a light without `position`.
Scene parse_scene(std::string_view json_text, const Scene& base = {});

/// Reads and parses a scene file; errors are prefixed with the path.
/// \throw core::IOError when the file cannot be read; core::InvalidInput as parse_scene.
Scene read_scene(const std::filesystem::path& path, const Scene& base = {});

/// Checks a scene built in code against the same rules as parse_scene.
/// \throw core::InvalidInput naming the offending field.
void validate(const Scene& scene);

std::string_view to_string(Shading s);
std::string_view to_string(SpecularModel s);
std::string_view to_string(Interpolation i);
std::string_view to_string(Cull c);
/// \throw core::InvalidInput listing the accepted names.
Shading parse_shading(std::string_view name);

}  // namespace subdivkit::scene
