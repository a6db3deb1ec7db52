// `bumpdemo combiners` with texture shaders: the vertex half. Every unit gets the
// (s, t, r, q) its source names (bumpdemo.techniques.combiner_setup.COORDINATE_SOURCES):
// uv (uv_rect: in a rectangle texture's texels); the tangent-space unit light, half-angle or eye vector (normalised per vertex,
// q = 1, for dot products with the normal map); row k of the
// tangent-to-model matrix with q = the model-space eye vector's k-th component (what
// period bumpy-shiny code put in units 1-3 for the dot-product-reflect chain); or the
// clip-space depth pair for DOT_PRODUCT_DEPTH_REPLACE. Colours as setup.vert (the primary
// alpha too).
#include "common/transform.glsl"
#include "common/lighting.glsl"
#include "common/tangent.glsl"

uniform vec3 u_light_model;
uniform vec3 u_eye_model;
uniform vec3 u_light_color;
uniform float u_ambient;
uniform float u_shininess;
uniform float u_self_shadow;  // 1: the primary alpha is lut's ramp clamp(8 L_z, 0, 1)
uniform vec2 u_rect_size;  // texels of the setup's (first) rectangle texture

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
    vec4 uv_rect = vec4(in_texcoord * u_rect_size, 0.0, 1.0);
    vec3 l_model = u_light_model - in_position;
    vec3 e_model = u_eye_model - in_position;
    vec3 h_model = safe_normalize(safe_normalize(l_model) + safe_normalize(e_model));
    vec4 light_t = vec4(to_tangent(safe_normalize(l_model), in_tangent, in_binormal,
                                   in_normal), 1.0);
    vec4 half_t = vec4(to_tangent(h_model, in_tangent, in_binormal, in_normal), 1.0);
    vec4 eye_t = vec4(to_tangent(safe_normalize(e_model), in_tangent, in_binormal,
                                 in_normal), 1.0);
    vec4 row0 = vec4(in_tangent.x, in_binormal.x, in_normal.x, e_model.x);
    vec4 row1 = vec4(in_tangent.y, in_binormal.y, in_normal.y, e_model.y);
    vec4 row2 = vec4(in_tangent.z, in_binormal.z, in_normal.z, e_model.z);
    vec4 depth_p = vec4(0.0, 0.0, 0.5 * (gl_Position.z + gl_Position.w), 1.0);
    vec4 depth_q = vec4(0.0, 0.0, gl_Position.w, 1.0);
    TEXCOORD_ASSIGNMENTS
    v_primary = vec4(fixed_function_light(in_position, in_normal, u_light_model,
                                          u_light_color, u_ambient),
                     mix(1.0, clamp(8.0 * light_t.z, 0.0, 1.0), u_self_shadow));
    float lit = dot(in_normal, safe_normalize(l_model)) > 0.0 ? 1.0 : 0.0;
    float spec = lit * pow(max(dot(in_normal, h_model), 0.0), u_shininess);
    v_secondary = vec4(clamp(u_light_color * spec, 0.0, 1.0), 0.0);
}
