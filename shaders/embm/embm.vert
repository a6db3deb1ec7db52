// `embm`: the vertex half. Unit 0 reads the DSDT map at the texture coordinates; unit 1
// gets GL_SPHERE_MAP texture generation: u = the unit eye-to-vertex vector and n the
// normal, both in eye space, r = u − 2n(n·u), (s, t) = r.xy / m + ½ with
// m = 2·sqrt(rx² + ry² + (rz + 1)²). Units 2 and 3 are unused (NONE).
#include "common/transform.glsl"

uniform vec3 u_eye_model;
uniform mat3 u_model_to_eye;  // the model-view matrix's rotation

in vec3 in_normal;
in vec2 in_texcoord;

out vec4 v_texcoord0;
out vec4 v_texcoord1;
out vec4 v_texcoord2;
out vec4 v_texcoord3;

void main() {
    transform_vertex();
    v_texcoord0 = vec4(in_texcoord, 0.0, 1.0);
    vec3 u = u_model_to_eye * normalize(in_position - u_eye_model);
    vec3 n = u_model_to_eye * in_normal;
    vec3 r = u - 2.0 * n * dot(n, u);
    float m = max(2.0 * sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0)), 1e-30);
    v_texcoord1 = vec4(r.xy / m + 0.5, 0.0, 1.0);
    v_texcoord2 = vec4(0.0, 0.0, 0.0, 1.0);
    v_texcoord3 = vec4(0.0, 0.0, 0.0, 1.0);
}
