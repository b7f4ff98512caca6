// Fragment shader of the OpenGL reference renderer. Started from the lecture's per-fragment
// shader (normalize the interpolated normal, light direction from the interpolated position,
// max(N.L, 0)) and extended to the whole of SCENE_FORMAT.md's model. Alpha marks coverage.

#if defined(SHADING_FLAT)
flat in vec3 v_color_front;
flat in vec3 v_color_back;
#elif defined(SHADING_GOURAUD)
INTERP in vec3 v_color_front;
INTERP in vec3 v_color_back;
#else
INTERP in vec3 v_position_world;
INTERP in vec3 v_normal_world;
#endif

out vec4 o_color;

void main() {
#if defined(SHADING_FLAT) || defined(SHADING_GOURAUD)
    vec3 c = gl_FrontFacing ? v_color_front : v_color_back;
#else
    vec3 p_world = v_position_world;
    vec3 n_world = normalize(v_normal_world);
    vec3 c = (u_two_sided && !gl_FrontFacing) ? shade(p_world, -n_world, u_back, true)
                                              : shade(p_world, n_world, u_front, false);
#endif
    o_color = vec4(c, 1.0);
}
