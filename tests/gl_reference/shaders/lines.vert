// Vertex shader of the reference's wireframe overlay (SCENE_FORMAT.md, toolkit keys): the edges
// of every triangle that survives culling, as GL_LINES. The C++ side prepends "#version 330 core".

layout(location = 0) in vec3 a_position_object;

uniform mat4 u_model_view_projection;

out float v_eye_depth;  // w_clip: the eye-space distance along the view axis

void main() {
    gl_Position = u_model_view_projection * vec4(a_position_object, 1.0);
    v_eye_depth = gl_Position.w;
}
