// Vertex shader of the OpenGL reference renderer (tests/gl_reference). The C++ side prepends
// "#version 330 core" and one of SHADING_FLAT / SHADING_GOURAUD / SHADING_PER_FRAGMENT, plus
// INTERP (smooth for `interpolation: perspective`, noperspective for `linear`).
// Every space is named: a_*_object (mesh space), *_world (after model_matrix), gl_Position clip.

layout(location = 0) in vec3 a_position_object;
#if defined(SHADING_FLAT)
// Flat: the CPU unwelds the triangles and gives every corner its face's world-space centroid
// and geometric normal normalize((B - A) x (C - A)), computed in double precision.
// All three corners carry the same values, so lighting them in this stage gives the one
// colour of the triangle whichever vertex is the provoking one.
layout(location = 1) in vec3 a_face_normal_world;
layout(location = 2) in vec3 a_centroid_world;
flat out vec3 v_color_front;
flat out vec3 v_color_back;
#else
layout(location = 1) in vec3 a_normal_object;
#endif

uniform mat4 u_model_view_projection;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
// Perturbation::near_clip_scale: a user clip plane at w_clip = near·scale (w_clip is the eye
// depth), enabled only when the scale is not 1.
uniform float u_perturb_near_clip;

#if defined(SHADING_GOURAUD)
INTERP out vec3 v_color_front;
INTERP out vec3 v_color_back;
#elif defined(SHADING_PER_FRAGMENT)
INTERP out vec3 v_position_world;
INTERP out vec3 v_normal_world;
#endif

void main() {
    gl_Position = u_model_view_projection * vec4(a_position_object, 1.0);
    gl_ClipDistance[0] = gl_Position.w - u_perturb_near_clip;
#if defined(SHADING_FLAT)
    // Lit once per triangle at its centroid with the geometric normal.
    v_color_front = shade(a_centroid_world, a_face_normal_world, u_front, false);
    v_color_back = u_two_sided ? shade(a_centroid_world, -a_face_normal_world, u_back, true)
                               : v_color_front;
#else
    vec4 p_world = u_model * vec4(a_position_object, 1.0);
    vec3 n_world = normalize(u_normal_matrix * a_normal_object);
#if defined(SHADING_GOURAUD)
    // Lit at the vertex, clamped, then interpolated; a back face uses -N and the back material.
    v_color_front = shade(p_world.xyz, n_world, u_front, false);
    v_color_back = u_two_sided ? shade(p_world.xyz, -n_world, u_back, true) : v_color_front;
#else
    v_position_world = p_world.xyz;
    v_normal_world = n_world;
#endif
#endif
}
