// `lut`: the vertex half of the lookup-table pipeline (techniques/lut/setup.py). Units
// 0 and 3 read uv, unit 1 the tangent-space unit light vector, unit 2 the unit
// half-angle vector (both normalised per vertex, q = 1, as period programs put them in
// texture coordinates; the texture shaders dot the *interpolated* vectors). The
// primary colour's alpha carries the self-shadowing ramp s = clamp(8 L_z, 0, 1) of the
// vertex, for the combiners; the secondary colour is unused (0).
#include "common/transform.glsl"
#include "common/lighting.glsl"
#include "common/tangent.glsl"

uniform vec3 u_light_model;
uniform vec3 u_eye_model;

in vec3 in_normal;
in vec3 in_tangent;
in vec3 in_binormal;
in vec2 in_texcoord;

TEXCOORD_OUTPUTS
out vec4 v_primary;
out vec4 v_secondary;

void main() {
    transform_vertex();
    vec4 uv = vec4(in_texcoord, 0.0, 1.0);
    vec3 l_model = safe_normalize(u_light_model - in_position);
    vec3 e_model = safe_normalize(u_eye_model - in_position);
    vec3 h_model = safe_normalize(l_model + e_model);
    vec3 l_t = to_tangent(l_model, in_tangent, in_binormal, in_normal);
    vec4 light_t = vec4(l_t, 1.0);
    vec4 half_t = vec4(to_tangent(h_model, in_tangent, in_binormal, in_normal), 1.0);
    TEXCOORD_ASSIGNMENTS
    v_primary = vec4(1.0, 1.0, 1.0, clamp(8.0 * l_t.z, 0.0, 1.0));
    v_secondary = vec4(0.0);
}
