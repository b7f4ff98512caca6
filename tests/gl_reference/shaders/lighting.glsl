// SCENE_FORMAT.md's lighting equation, shared by both stages (prepended to each).
//   c = ke + global_ambient*ka + sum_i [ ka*La*(att*spot | 1) + att*spot*(kd*Ld*diffuse + ks*Ls*spec) ]
// clamped to [0, 1]. N is the unit normal, V the unit vector towards the viewer, P the point.

#define MAX_LIGHTS 8

struct Material {
    vec3 ka;
    vec3 kd;
    vec3 ks;
    vec3 ke;
    float shininess;
};

struct Light {
    vec4 position;         // w = 0: direction towards the light; else a point at xyz / w
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
    vec3 attenuation;      // a, b, c of 1 / (a + b d + c d^2)
    vec3 spot_direction;   // unit
    float spot_cos_cutoff; // cos(spot_cutoff)
    float spot_exponent;
    bool is_spot;          // spot_cutoff < 180
};

// LIGHT_COUNT (0 … MAX_LIGHTS) is a compile-time constant, prepended by the C++ side, so the
// loop below has a fixed trip count the compiler can unroll.
uniform Light u_lights[MAX_LIGHTS];
uniform Material u_front;
uniform Material u_back;
uniform vec3 u_global_ambient;
uniform vec3 u_eye_world;
uniform vec3 u_view_direction_world;  // -normalize(target - eye), used without local_viewer
uniform bool u_local_viewer;
uniform bool u_halfway;               // specular base max(N.H, 0) instead of max(R.V, 0)
uniform bool u_specular_gate;
uniform bool u_attenuate_ambient;
uniform bool u_two_sided;

// The negative controls' deliberate mistakes (gl_reference::Perturbation); 1, 1, 0, 0, 1 draw
// the image exactly as without them (×1 and +0 are exact).
uniform float u_perturb_color_scale;
uniform float u_perturb_back_color_scale;
uniform float u_perturb_shininess_offset;
uniform float u_perturb_spot_exponent_offset;
uniform float u_perturb_distance_scale;

// `back`: lit with the back material, for a back face of a two-sided scene.
vec3 shade(vec3 p, vec3 n, Material m, bool back) {
    vec3 v = u_local_viewer ? normalize(u_eye_world - p) : u_view_direction_world;
    vec3 c = m.ke + u_global_ambient * m.ka;
    for (int i = 0; i < LIGHT_COUNT; ++i) {
        Light light = u_lights[i];
        vec3 l;
        float att = 1.0;
        float spot = 1.0;
        if (light.position.w == 0.0) {
            l = normalize(light.position.xyz);
        } else {
            vec3 to_light = light.position.xyz / light.position.w - p;
            float d = length(to_light);
            l = to_light / d;
            float da = d * u_perturb_distance_scale;
            att = 1.0 / (light.attenuation.x + light.attenuation.y * da +
                         light.attenuation.z * da * da);
            if (light.is_spot) {
                float s = dot(-l, light.spot_direction);
                float exponent = light.spot_exponent + u_perturb_spot_exponent_offset;
                if (s < light.spot_cos_cutoff)
                    spot = 0.0;
                else if (exponent != 0.0)
                    spot = s > 0.0 ? pow(s, exponent) : 0.0;
            }
        }
        float n_dot_l = dot(n, l);
        float diffuse = max(n_dot_l, 0.0);
        float base = u_halfway ? max(dot(n, normalize(l + v)), 0.0)
                               : max(dot(2.0 * n_dot_l * n - l, v), 0.0);
        float spec = base > 0.0 ? pow(base, m.shininess + u_perturb_shininess_offset) : 0.0;
        if (u_specular_gate && n_dot_l <= 0.0) spec = 0.0;
        float ambient_scale = u_attenuate_ambient ? att * spot : 1.0;
        c += m.ka * light.ambient * ambient_scale +
             att * spot * (m.kd * light.diffuse * diffuse + m.ks * light.specular * spec);
    }
    c *= u_perturb_color_scale;
    if (back) c *= u_perturb_back_color_scale;
    return clamp(c, 0.0, 1.0);
}
