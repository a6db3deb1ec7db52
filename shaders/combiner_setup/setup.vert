// `bumpdemo combiners --out`: the vertex half for any register-combiner setup. Every
// texture unit of the setup's profile gets the coordinates its bound source needs (uv,
// light_t or half_t, as in dot3.vert): bumpdemo.techniques.base.texcoord_defines
// writes TEXCOORD_OUTPUTS (an `out vec4 v_texcoord<i>;` per unit) and TEXCOORD_ASSIGNMENTS
// (`v_texcoord<i> = <source>;` per unit) from the profile's unit count. The primary and
// secondary colours come from per-vertex fixed-function lighting (diffuse + ambient,
// and the separate specular colour); the primary alpha is 1, or lut's self-shadowing
// ramp (--primary-alpha self-shadow).
#include "common/transform.glsl"
#include "common/lighting.glsl"
#include "common/tangent.glsl"

uniform vec3 u_light_model;
uniform vec3 u_eye_model;
uniform vec3 u_light_color;
uniform float u_ambient;
uniform float u_shininess;
uniform float u_self_shadow;  // 1: the primary alpha is lut's ramp clamp(8 L_z, 0, 1)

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
    vec3 l_model = u_light_model - in_position;
    vec3 h_model = safe_normalize(safe_normalize(l_model)
                                  + safe_normalize(u_eye_model - in_position));
    vec4 light_t = vec4(to_tangent(l_model, in_tangent, in_binormal, in_normal), 1.0);
    vec4 half_t = vec4(to_tangent(h_model, in_tangent, in_binormal, in_normal), 1.0);
    TEXCOORD_ASSIGNMENTS
    float ramp = clamp(8.0 * to_tangent(safe_normalize(l_model), in_tangent, in_binormal,
                                        in_normal).z, 0.0, 1.0);
    v_primary = vec4(fixed_function_light(in_position, in_normal, u_light_model,
                                          u_light_color, u_ambient),
                     mix(1.0, ramp, u_self_shadow));
    float lit = dot(in_normal, safe_normalize(l_model)) > 0.0 ? 1.0 : 0.0;
    float spec = lit * pow(max(dot(in_normal, h_model), 0.0), u_shininess);
    v_secondary = vec4(clamp(u_light_color * spec, 0.0, 1.0), 0.0);
}
