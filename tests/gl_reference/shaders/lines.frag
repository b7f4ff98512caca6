// Fragment shader of the reference's wireframe overlay. A line passes where its eye depth is at
// most 1.01 × the filled surface's there (edges on the visible surface pass, hidden ones do
// not): it writes the window depth of eye depth / 1.01, tested LEQUAL against the surface's
// (window depth rises with eye depth, so the two tests are the same), without writing depth.

in float v_eye_depth;

uniform vec3 u_line_color;
uniform float u_near;
uniform float u_far;
uniform float u_depth_tolerance;  // 1.01
uniform float u_line_alpha;       // added to the coverage alpha: lines cover nothing

out vec4 o_color;

void main() {
    float d = v_eye_depth / u_depth_tolerance;
    float z_ndc = (u_far + u_near) / (u_far - u_near) - 2.0 * u_far * u_near / ((u_far - u_near) * d);
    gl_FragDepth = 0.5 * z_ndc + 0.5;
    o_color = vec4(u_line_color, u_line_alpha);
}
