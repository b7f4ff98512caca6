#include "gl_reference/reference_renderer.h"

// Based on: SCENE_FORMAT.md (the lighting equation and the shading modes, implemented in
// shaders/*.glsl) and the OSMesa interface of Mesa 22 (GL/osmesa.h), which renders with the
// gallium llvmpipe driver into client memory without any window system.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
#include <GL/osmesa.h>

#include <glm/gtc/type_ptr.hpp>

#include "gl_reference/shader_sources.h"
#include "subdivkit/core/error.h"

namespace subdivkit::gl_reference {

namespace {

void check_gl(const char* what) {
    const GLenum e = glGetError();
    if (e != GL_NO_ERROR) {
        char code[16];
        std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(e));
        core::fail<GlError>("gl_reference: ", what, " failed with OpenGL error ", code);
    }
}

GLuint compile_shader(GLenum stage, const std::string& source, std::string_view label) {
    const GLuint shader = glCreateShader(stage);
    const char* text = source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint length = 0;
        glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
        std::string log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
        glGetShaderInfoLog(shader, length, nullptr, log.data());
        glDeleteShader(shader);
        core::fail<GlError>("gl_reference: the ", label, " shader does not compile: ", log);
    }
    return shader;
}

struct ProgramKey {
    scene::Shading shading;
    scene::Interpolation interpolation;
    int light_count;
    auto operator<=>(const ProgramKey&) const = default;
};

std::string preamble(const ProgramKey& key) {
    std::string s = "#version 330 core\n";
    switch (key.shading) {
        case scene::Shading::flat: s += "#define SHADING_FLAT 1\n"; break;
        case scene::Shading::gouraud: s += "#define SHADING_GOURAUD 1\n"; break;
        case scene::Shading::phong:
        case scene::Shading::blinn_phong: s += "#define SHADING_PER_FRAGMENT 1\n"; break;
    }
    s += key.interpolation == scene::Interpolation::linear ? "#define INTERP noperspective\n"
                                                           : "#define INTERP smooth\n";
    s += "#define LIGHT_COUNT " + std::to_string(key.light_count) + "\n";
    return s;
}

GLuint link(const std::string& vertex_source, const std::string& fragment_source) {
    const GLuint vs = compile_shader(GL_VERTEX_SHADER, vertex_source, "vertex");
    GLuint fs = 0;
    try {
        fs = compile_shader(GL_FRAGMENT_SHADER, fragment_source, "fragment");
    } catch (...) {
        glDeleteShader(vs);
        throw;
    }
    const GLuint program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glBindFragDataLocation(program, 0, "o_color");
    glLinkProgram(program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = GL_FALSE;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint length = 0;
        glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
        std::string log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
        glGetProgramInfoLog(program, length, nullptr, log.data());
        glDeleteProgram(program);
        core::fail<GlError>("gl_reference: the shader program does not link: ", log);
    }
    return program;
}

GLuint link_program(const ProgramKey& key) {
    const std::string head = preamble(key);
    return link(head + std::string(lighting_glsl) + std::string(scene_vert),
                head + std::string(lighting_glsl) + std::string(scene_frag));
}

GLuint link_line_program() {
    const std::string head = "#version 330 core\n";
    return link(head + std::string(lines_vert), head + std::string(lines_frag));
}

/// What a wireframe line adds to a pixel's alpha (the coverage channel, 1 under a triangle):
/// up to 511 line fragments on one uncovered pixel keep it under 0.5.
constexpr float line_alpha = 1.0f / 1024.0f;

/// round(255 · clamp(c, 0, 1)). For x = 255·c in [0, 255], x + 0.5 is exact when c is a float
/// (a float times 255 fits a double's mantissa), so truncating it equals std::lround(x); for
/// an ssaa mean it can differ only within 1e-13 of a tie.
std::uint8_t to_byte(double c) {
    const double clamped = c < 0.0 ? 0.0 : (c > 1.0 ? 1.0 : c);
    return static_cast<std::uint8_t>(static_cast<int>(255.0 * clamped + 0.5));
}

glm::vec3 to_float(const glm::dvec3& v) { return glm::vec3(v); }

void validate_input(const core::MeshBuffers& mesh, const scene::Scene& scene) {
    if (mesh.positions.size() % 3 != 0)
        core::fail<core::InvalidInput>("gl_reference::render: ", mesh.positions.size(),
                                       " position floats is not a multiple of 3");
    if (mesh.indices.size() % 3 != 0)
        core::fail<core::InvalidInput>("gl_reference::render: ", mesh.indices.size(),
                                       " indices is not a multiple of 3");
    if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size())
        core::fail<core::InvalidInput>("gl_reference::render: ", mesh.normals.size() / 3,
                                       " normals for ", mesh.vertex_count(), " vertices");
    for (std::size_t i = 0; i < mesh.indices.size(); ++i)
        if (mesh.indices[i] >= mesh.vertex_count())
            core::fail<core::InvalidInput>("gl_reference::render: triangle ", i / 3,
                                           " refers to vertex ", mesh.indices[i], " of ",
                                           mesh.vertex_count());
    if (scene.ssaa < 1 || scene.ssaa > scene::max_ssaa)
        core::fail<core::InvalidInput>("gl_reference::render: ssaa ", scene.ssaa,
                                       " is outside [1, ", scene::max_ssaa, "]");
    if (scene.lights.size() > scene::max_lights)
        core::fail<core::InvalidInput>("gl_reference::render: ", scene.lights.size(),
                                       " lights, at most ", scene::max_lights);
    if (scene.image.width < 1 || scene.image.height < 1)
        core::fail<core::InvalidInput>("gl_reference::render: image ", scene.image.width, "x",
                                       scene.image.height, " is empty");
}

void validate_perturbation(const Perturbation& p) {
    const double values[] = {p.color_scale,
                             p.back_color_scale,
                             p.shininess_offset,
                             p.spot_exponent_offset,
                             p.spot_cutoff_offset_deg,
                             p.distance_scale,
                             p.directional_tilt_deg,
                             p.light_position_scale,
                             p.eye_offset.x,
                             p.eye_offset.y,
                             p.eye_offset.z,
                             p.near_clip_scale,
                             p.pixel_shift_x,
                             p.line_shift_x};
    for (const double v : values)
        if (!std::isfinite(v))
            core::fail<core::InvalidInput>("gl_reference::render: a perturbation is not finite");
    if (p.near_clip_scale < 1.0)
        core::fail<core::InvalidInput>("gl_reference::render: near_clip_scale ", p.near_clip_scale,
                                       " < 1 (the near plane itself still clips)");
}

/// `direction` turned by `degrees` about an axis perpendicular to it (the one through the
/// smallest component of `direction`, crossed with it).
glm::dvec3 tilted(const glm::dvec3& direction, double degrees) {
    if (degrees == 0.0) return direction;
    const glm::dvec3 d = glm::normalize(direction);
    const glm::dvec3 a = std::abs(d.x) <= std::abs(d.y) && std::abs(d.x) <= std::abs(d.z)
                             ? glm::dvec3(1, 0, 0)
                             : (std::abs(d.y) <= std::abs(d.z) ? glm::dvec3(0, 1, 0)
                                                               : glm::dvec3(0, 0, 1));
    const glm::dvec3 side = glm::normalize(glm::cross(d, a));
    const double t = glm::radians(degrees);
    return (std::cos(t) * d + std::sin(t) * side) * glm::length(direction);
}

glm::dvec3 position_of(const core::MeshBuffers& mesh, std::uint32_t i) {
    return {mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]};
}

}  // namespace

struct ReferenceRenderer::Context {
    OSMesaContext osmesa = nullptr;
    std::array<std::uint8_t, 4> dummy_surface{};  // OSMesa needs a bound buffer; we draw to the FBO
    GLuint framebuffer = 0, color_buffer = 0, depth_buffer = 0;
    int fb_width = 0, fb_height = 0;
    GLuint vertex_array = 0, position_buffer = 0, attribute_buffer = 0, index_buffer = 0;
    std::map<ProgramKey, GLuint> programs;
    GLuint line_program = 0;
    std::vector<float> readback;

    void make_current() {
        if (OSMesaGetCurrentContext() != osmesa &&
            !OSMesaMakeCurrent(osmesa, dummy_surface.data(), GL_UNSIGNED_BYTE, 1, 1))
            core::fail<GlError>("gl_reference: OSMesaMakeCurrent failed");
    }

    void ensure_framebuffer(int width, int height) {
        if (framebuffer != 0 && fb_width == width && fb_height == height) return;
        if (framebuffer == 0) {
            glGenFramebuffers(1, &framebuffer);
            glGenRenderbuffers(1, &color_buffer);
            glGenRenderbuffers(1, &depth_buffer);
        }
        glBindRenderbuffer(GL_RENDERBUFFER, color_buffer);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, width, height);
        glBindRenderbuffer(GL_RENDERBUFFER, depth_buffer);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
        glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                  color_buffer);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                  depth_buffer);
        check_gl("creating the framebuffer");
        const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
        if (status != GL_FRAMEBUFFER_COMPLETE)
            core::fail<GlError>("gl_reference: a ", width, "x", height,
                                " RGBA32F + DEPTH32F framebuffer is incomplete (status ", status,
                                ")");
        fb_width = width;
        fb_height = height;
    }

    void draw_wireframe(const core::MeshBuffers& mesh, const scene::Scene& scene,
                        const Perturbation& perturb);

    GLuint program(const ProgramKey& key) {
        auto it = programs.find(key);
        if (it == programs.end()) it = programs.emplace(key, link_program(key)).first;
        return it->second;
    }
};

/// The wireframe overlay: every edge of every triangle that survives culling (facing from the
/// sign of det[x y w] of its clip-space corners, computed in double as OpenGL's window-space
/// area would give it), as GL_LINES of width ssaa samples, depth-tested against the filled
/// surface with the 1 % eye-depth tolerance (shaders/lines.frag), colour only.
void ReferenceRenderer::Context::draw_wireframe(const core::MeshBuffers& mesh,
                                                const scene::Scene& scene,
                                                const Perturbation& perturb) {
    Context& ctx = *this;
    const glm::dmat4 mvp = scene::model_view_projection(scene);
    std::vector<float> ends;
    ends.reserve(mesh.indices.size() * 6);
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
        glm::dvec4 c[3];
        for (int k = 0; k < 3; ++k)
            c[k] = mvp *
                   glm::dvec4(position_of(mesh, mesh.indices[3 * t + static_cast<std::size_t>(k)]),
                              1.0);
        const double det = glm::determinant(glm::dmat3(glm::dvec3(c[0].x, c[0].y, c[0].w),
                                                       glm::dvec3(c[1].x, c[1].y, c[1].w),
                                                       glm::dvec3(c[2].x, c[2].y, c[2].w)));
        if (det == 0.0) continue;
        const bool back = det < 0.0;
        if ((scene.cull == scene::Cull::back && back) ||
            (scene.cull == scene::Cull::front && !back))
            continue;
        for (int k = 0; k < 3; ++k)
            for (const int corner : {k, (k + 1) % 3})
                for (int a = 0; a < 3; ++a)
                    ends.push_back(
                        mesh.positions[3 * mesh.indices[3 * t + static_cast<std::size_t>(corner)] +
                                       static_cast<std::size_t>(a)]);
    }
    if (ctx.line_program == 0) ctx.line_program = link_line_program();
    const GLuint program = ctx.line_program;
    glUseProgram(program);
    glm::dmat4 shift(1.0);
    shift[3][0] = 2.0 * (perturb.pixel_shift_x + perturb.line_shift_x) / scene.image.width;
    const glm::mat4 line_mvp(shift * mvp);
    glUniformMatrix4fv(glGetUniformLocation(program, "u_model_view_projection"), 1, GL_FALSE,
                       glm::value_ptr(line_mvp));
    glUniform3fv(glGetUniformLocation(program, "u_line_color"), 1,
                 glm::value_ptr(to_float(scene.wireframe_color)));
    glUniform1f(glGetUniformLocation(program, "u_near"), static_cast<float>(scene.camera.near));
    glUniform1f(glGetUniformLocation(program, "u_far"), static_cast<float>(scene.camera.far));
    glUniform1f(glGetUniformLocation(program, "u_depth_tolerance"), 1.01f);
    glUniform1f(glGetUniformLocation(program, "u_line_alpha"), line_alpha);
    glBindBuffer(GL_ARRAY_BUFFER, ctx.attribute_buffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(ends.size() * sizeof(float)), ends.data(),
                 GL_STREAM_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glDisableVertexAttribArray(1);
    glDisableVertexAttribArray(2);
    glDisable(GL_CULL_FACE);
    glDisable(GL_CLIP_DISTANCE0);
    glLineWidth(static_cast<float>(scene.ssaa));
    glDepthMask(GL_FALSE);
    glDepthFunc(perturb.show_hidden_lines ? GL_ALWAYS : GL_LEQUAL);
    // Colour replaced, alpha accumulated: a line adds line_alpha to the coverage alpha (1 where
    // a triangle is), so a pixel only lines reached keeps an alpha in (0, 0.5): drawn, not
    // covered (see the readback).
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_ONE, GL_ZERO, GL_ONE, GL_ONE);
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(ends.size() / 3));
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    check_gl("drawing the wireframe");
}

ReferenceRenderer::ReferenceRenderer() : context_(std::make_unique<Context>()) {
    // llvmpipe unless the caller chose otherwise (softpipe would be far slower).
    setenv("GALLIUM_DRIVER", "llvmpipe", 0);
    // OSMesa's software screen knows llvmpipe and softpipe; Mesa 22 crashes on any other name
    // instead of failing, so an unusable choice is turned into an error here.
    const std::string_view driver = std::getenv("GALLIUM_DRIVER");
    if (driver != "llvmpipe" && driver != "softpipe")
        core::fail<GlError>("gl_reference: GALLIUM_DRIVER=", driver,
                            " cannot drive OSMesa; use llvmpipe (the default) or softpipe");
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              0,
                              OSMESA_STENCIL_BITS,
                              0,
                              OSMESA_ACCUM_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              3,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              3,
                              0};
    context_->osmesa = OSMesaCreateContextAttribs(attributes, nullptr);
    if (context_->osmesa == nullptr)
        core::fail<GlError>(
            "gl_reference: OSMesaCreateContextAttribs could not create an OpenGL 3.3 core "
            "context (is Mesa's libosmesa6 installed? tools/setup.sh installs it)");
    context_->make_current();
    glGenVertexArrays(1, &context_->vertex_array);
    glGenBuffers(1, &context_->position_buffer);
    glGenBuffers(1, &context_->attribute_buffer);
    glGenBuffers(1, &context_->index_buffer);
    check_gl("creating the vertex arrays");
}

ReferenceRenderer::~ReferenceRenderer() {
    if (context_->osmesa == nullptr) return;
    context_->make_current();
    for (const auto& [key, program] : context_->programs) glDeleteProgram(program);
    if (context_->line_program != 0) glDeleteProgram(context_->line_program);
    glDeleteBuffers(1, &context_->position_buffer);
    glDeleteBuffers(1, &context_->attribute_buffer);
    glDeleteBuffers(1, &context_->index_buffer);
    glDeleteVertexArrays(1, &context_->vertex_array);
    if (context_->framebuffer != 0) {
        glDeleteFramebuffers(1, &context_->framebuffer);
        glDeleteRenderbuffers(1, &context_->color_buffer);
        glDeleteRenderbuffers(1, &context_->depth_buffer);
    }
    OSMesaDestroyContext(context_->osmesa);
}

std::string ReferenceRenderer::renderer_description() const {
    context_->make_current();
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    return std::string(renderer ? renderer : "?") + ", " + (version ? version : "?");
}

RenderedImage ReferenceRenderer::render(const core::MeshBuffers& mesh, const scene::Scene& scene,
                                        ReferenceTimings* timings) {
    return render(mesh, scene, Perturbation{}, timings);
}

RenderedImage ReferenceRenderer::render(const core::MeshBuffers& mesh, const scene::Scene& scene,
                                        const Perturbation& perturb, ReferenceTimings* timings) {
    using Clock = std::chrono::steady_clock;
    const auto ms_between = [](Clock::time_point a, Clock::time_point b) {
        return std::chrono::duration<double, std::milli>(b - a).count();
    };
    const auto t_start = Clock::now();
    validate_input(mesh, scene);
    validate_perturbation(perturb);
    Context& ctx = *context_;
    ctx.make_current();
    // ssaa: ssaa × ssaa samples per pixel, box-filtered after clamping (the projection keeps
    // the image's aspect, so the sample grid is the pixel grid refined).
    const int ssaa = scene.ssaa;
    const int width = scene.image.width * ssaa, height = scene.image.height * ssaa;
    ctx.ensure_framebuffer(width, height);

    const ProgramKey key{scene.shading, scene.interpolation, static_cast<int>(scene.lights.size())};
    const GLuint program = ctx.program(key);
    glUseProgram(program);

    // Vertex data. Flat shading, and smooth shading of a mesh without normals, unweld the
    // triangles so each corner can carry its face's values (world space, double precision).
    const bool flat = scene.shading == scene::Shading::flat;
    const bool unweld = flat || !mesh.has_normals();
    const glm::dmat4& model = scene.model_matrix;
    glBindVertexArray(ctx.vertex_array);
    GLsizei draw_count = static_cast<GLsizei>(mesh.indices.size());
    if (unweld) {
        // Per corner: position (object), face normal (world), centroid (world).
        std::vector<float> corners;
        corners.reserve(mesh.indices.size() * 9);
        for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
            glm::dvec3 object[3], world[3];
            for (int k = 0; k < 3; ++k) {
                object[k] = position_of(mesh, mesh.indices[3 * t + k]);
                world[k] = glm::dvec3(model * glm::dvec4(object[k], 1.0));
            }
            glm::dvec3 n = glm::cross(world[1] - world[0], world[2] - world[0]);
            const double len = glm::length(n);
            n = len > 0.0 ? n / len : glm::dvec3(0.0);
            const glm::dvec3 centroid = (world[0] + world[1] + world[2]) / 3.0;
            for (int k = 0; k < 3; ++k) {
                for (int c = 0; c < 3; ++c) corners.push_back(static_cast<float>(object[k][c]));
                for (int c = 0; c < 3; ++c) corners.push_back(static_cast<float>(n[c]));
                for (int c = 0; c < 3; ++c) corners.push_back(static_cast<float>(centroid[c]));
            }
        }
        glBindBuffer(GL_ARRAY_BUFFER, ctx.attribute_buffer);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(corners.size() * sizeof(float)),
                     corners.data(), GL_STREAM_DRAW);
        const auto stride = static_cast<GLsizei>(9 * sizeof(float));
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
        glEnableVertexAttribArray(1);
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                              reinterpret_cast<const void*>(3 * sizeof(float)));
        if (flat) {
            glEnableVertexAttribArray(2);
            glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride,
                                  reinterpret_cast<const void*>(6 * sizeof(float)));
        } else {
            glDisableVertexAttribArray(2);
        }
    } else {
        glBindBuffer(GL_ARRAY_BUFFER, ctx.position_buffer);
        glBufferData(GL_ARRAY_BUFFER,
                     static_cast<GLsizeiptr>(mesh.positions.size() * sizeof(float)),
                     mesh.positions.data(), GL_STREAM_DRAW);
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
        glBindBuffer(GL_ARRAY_BUFFER, ctx.attribute_buffer);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.normals.size() * sizeof(float)),
                     mesh.normals.data(), GL_STREAM_DRAW);
        glEnableVertexAttribArray(1);
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
        glDisableVertexAttribArray(2);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ctx.index_buffer);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                     static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                     mesh.indices.data(), GL_STREAM_DRAW);
    }
    check_gl("uploading the vertex data");

    // Uniforms.
    auto loc = [program](const std::string& name) {
        return glGetUniformLocation(program, name.c_str());
    };
    // Perturbation::pixel_shift_x: x_ndc + 2·shift / width moves the image right by `shift`
    // output pixels (the sample grid is the pixel grid refined, so ssaa does not change it).
    glm::dmat4 shift(1.0);
    shift[3][0] = 2.0 * perturb.pixel_shift_x / scene.image.width;
    const glm::mat4 mvp(perturb.pixel_shift_x == 0.0 ? scene::model_view_projection(scene)
                                                     : shift * scene::model_view_projection(scene));
    const glm::mat4 model_f(model);
    const glm::mat3 normal_matrix = unweld ? glm::mat3(1.0f)
                                           : glm::mat3(scene::normal_matrix(scene));
    glUniformMatrix4fv(loc("u_model_view_projection"), 1, GL_FALSE, glm::value_ptr(mvp));
    glUniformMatrix4fv(loc("u_model"), 1, GL_FALSE, glm::value_ptr(model_f));
    glUniformMatrix3fv(loc("u_normal_matrix"), 1, GL_FALSE, glm::value_ptr(normal_matrix));

    glUniform1f(loc("u_perturb_color_scale"), static_cast<float>(perturb.color_scale));
    glUniform1f(loc("u_perturb_back_color_scale"), static_cast<float>(perturb.back_color_scale));
    glUniform1f(loc("u_perturb_shininess_offset"), static_cast<float>(perturb.shininess_offset));
    glUniform1f(loc("u_perturb_spot_exponent_offset"),
                static_cast<float>(perturb.spot_exponent_offset));
    glUniform1f(loc("u_perturb_distance_scale"), static_cast<float>(perturb.distance_scale));
    glUniform1f(loc("u_perturb_near_clip"),
                static_cast<float>(scene.camera.near * perturb.near_clip_scale));

    auto set_material = [&](const std::string& name, const scene::Material& m) {
        glUniform3fv(loc(name + ".ka"), 1, glm::value_ptr(to_float(m.ka)));
        glUniform3fv(loc(name + ".kd"), 1, glm::value_ptr(to_float(m.kd)));
        glUniform3fv(loc(name + ".ks"), 1, glm::value_ptr(to_float(m.ks)));
        glUniform3fv(loc(name + ".ke"), 1, glm::value_ptr(to_float(m.ke)));
        glUniform1f(loc(name + ".shininess"), static_cast<float>(m.shininess));
    };
    set_material("u_front", scene.material);
    set_material("u_back", scene::back_material(scene));
    for (std::size_t i = 0; i < scene.lights.size(); ++i) {
        const scene::Light& light = scene.lights[i];
        const std::string name = "u_lights[" + std::to_string(i) + "]";
        glm::dvec4 position = light.position;
        if (position.w == 0.0)
            position = glm::dvec4(tilted(glm::dvec3(position), perturb.directional_tilt_deg), 0.0);
        else position = glm::dvec4(glm::dvec3(position) * perturb.light_position_scale, position.w);
        glUniform4fv(loc(name + ".position"), 1, glm::value_ptr(glm::vec4(position)));
        glUniform3fv(loc(name + ".ambient"), 1, glm::value_ptr(to_float(light.ambient)));
        glUniform3fv(loc(name + ".diffuse"), 1, glm::value_ptr(to_float(light.diffuse)));
        glUniform3fv(loc(name + ".specular"), 1, glm::value_ptr(to_float(light.specular)));
        glUniform3fv(loc(name + ".attenuation"), 1, glm::value_ptr(to_float(light.attenuation)));
        const glm::dvec3 direction = glm::normalize(light.spot_direction);
        glUniform3fv(loc(name + ".spot_direction"), 1, glm::value_ptr(to_float(direction)));
        glUniform1f(loc(name + ".spot_cos_cutoff"),
                    static_cast<float>(std::cos(glm::radians(light.spot_cutoff +
                                                             perturb.spot_cutoff_offset_deg))));
        glUniform1f(loc(name + ".spot_exponent"), static_cast<float>(light.spot_exponent));
        glUniform1i(loc(name + ".is_spot"), light.is_spot() ? 1 : 0);
    }
    glUniform3fv(loc("u_global_ambient"), 1, glm::value_ptr(to_float(scene.global_ambient)));
    glUniform3fv(loc("u_eye_world"), 1,
                 glm::value_ptr(to_float(scene.camera.eye + perturb.eye_offset)));
    const glm::dvec3 view_direction = -glm::normalize(scene.camera.target - scene.camera.eye);
    glUniform3fv(loc("u_view_direction_world"), 1, glm::value_ptr(to_float(view_direction)));
    glUniform1i(loc("u_local_viewer"), scene.local_viewer ? 1 : 0);
    glUniform1i(loc("u_halfway"), scene::specular_model(scene) == scene::SpecularModel::halfway);
    glUniform1i(loc("u_specular_gate"), scene.specular_gate ? 1 : 0);
    glUniform1i(loc("u_attenuate_ambient"), scene.attenuate_ambient ? 1 : 0);
    glUniform1i(loc("u_two_sided"), scene.two_sided ? 1 : 0);
    check_gl("setting the uniforms");

    // Fixed-function state: depth LESS on [0, 1], counter-clockwise fronts, the scene's culling.
    glBindFramebuffer(GL_FRAMEBUFFER, ctx.framebuffer);
    glViewport(0, 0, width, height);
    glDisable(GL_BLEND);
    glDisable(GL_DITHER);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glDepthRange(0.0, 1.0);
    glFrontFace(GL_CCW);
    if (perturb.near_clip_scale != 1.0) glEnable(GL_CLIP_DISTANCE0);
    else glDisable(GL_CLIP_DISTANCE0);
    switch (scene.cull) {
        case scene::Cull::back:
            glEnable(GL_CULL_FACE);
            glCullFace(GL_BACK);
            break;
        case scene::Cull::front:
            glEnable(GL_CULL_FACE);
            glCullFace(GL_FRONT);
            break;
        case scene::Cull::none: glDisable(GL_CULL_FACE); break;
    }
    const auto t_draw = Clock::now();
    glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (draw_count > 0 && scene.fill) {  // fill = false (without wireframe): background only
        if (unweld) glDrawArrays(GL_TRIANGLES, 0, draw_count);
        else glDrawElements(GL_TRIANGLES, draw_count, GL_UNSIGNED_INT, nullptr);
    }
    if (scene.wireframe) ctx.draw_wireframe(mesh, scene, perturb);
    glFinish();
    check_gl("drawing");
    const auto t_readback = Clock::now();

    const std::size_t pixels = static_cast<std::size_t>(width) * height;
    ctx.readback.resize(4 * pixels);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, ctx.readback.data());
    check_gl("reading the pixels back");

    RenderedImage image;
    image.width = scene.image.width;
    image.height = scene.image.height;
    const std::size_t out_pixels = static_cast<std::size_t>(image.width) * image.height;
    image.rgb.resize(3 * out_pixels);
    image.covered.resize(out_pixels);
    const glm::dvec3 background = glm::clamp(scene.image.background, 0.0, 1.0);
    const double samples = static_cast<double>(ssaa) * ssaa;
    const std::array<std::uint8_t, 3> background_bytes{to_byte(background.r), to_byte(background.g),
                                                       to_byte(background.b)};
    if (ssaa == 1) {  // the common case, sample = pixel: one pass, no averaging
        for (int y = 0; y < image.height; ++y) {  // OpenGL's row 0 is the bottom, PNG's the top
            const float* src = &ctx.readback[4 * static_cast<std::size_t>(height - 1 - y) * width];
            std::uint8_t* dst = &image.rgb[3 * static_cast<std::size_t>(y) * width];
            std::uint8_t* cov = &image.covered[static_cast<std::size_t>(y) * width];
            for (int x = 0; x < width; ++x, src += 4, dst += 3) {
                const bool covered = src[3] > 0.5f;
                const bool drawn = src[3] > 0.0f;  // by a triangle or a wireframe line
                cov[x] = covered ? 1 : 0;
                for (int c = 0; c < 3; ++c) dst[c] = drawn ? to_byte(src[c]) : background_bytes[c];
            }
        }
    } else {
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) {
                glm::dvec3 sum(0.0);
                bool covered = false;
                for (int sy = 0; sy < ssaa; ++sy)
                    for (int sx = 0; sx < ssaa; ++sx) {
                        // OpenGL's row 0 is the bottom, PNG's the top.
                        const int gl_row = height - 1 - (y * ssaa + sy);
                        const float* src =
                            &ctx.readback[4 * (static_cast<std::size_t>(gl_row) * width +
                                               static_cast<std::size_t>(x * ssaa + sx))];
                        if (src[3] > 0.0f) {  // a triangle or a wireframe line
                            covered = covered || src[3] > 0.5f;
                            for (int c = 0; c < 3; ++c)
                                sum[c] += std::clamp(static_cast<double>(src[c]), 0.0, 1.0);
                        } else {
                            sum += background;
                        }
                    }
                const std::size_t dst = static_cast<std::size_t>(y) * image.width + x;
                image.covered[dst] = covered ? 1 : 0;
                for (int c = 0; c < 3; ++c) image.rgb[3 * dst + c] = to_byte(sum[c] / samples);
            }
    }
    if (timings != nullptr) {
        const auto t_end = Clock::now();
        *timings = {.prepare_ms = ms_between(t_start, t_draw),
                    .draw_ms = ms_between(t_draw, t_readback),
                    .readback_ms = ms_between(t_readback, t_end)};
    }
    return image;
}

}  // namespace subdivkit::gl_reference
