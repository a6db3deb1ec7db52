// lut's error-budget steps: the exact BRDF per pixel on the mesh (common/brdf.glsl),
// with lut's approximations switched on one at a time (each implies the ones before):
//   STEP_VERTEX:  L, V, H interpolated from the vertices, not renormalised (the texture
//                 shaders dot the interpolated vectors), and the vertex's ramp s;
//   STEP_8BIT:    the SIGNED_RGB8 normal map (signed mips, vectors times mag), its
//                 filtered vector used as is, as the texture shaders dot it;
//   BRDF_TABLE_VARIABLES: the BRDF's two-variable form (N.V = N.L);
//   STEP_TABLE:   the table's texel value at (N.L, N.H) instead of the formula (float
//                 cell means, or the 8-bit table: whatever u_table holds).
#define BRDF_MODE 1
#include "common/exact_shading.glsl"

uniform sampler2D u_normal_map;  // float vectors (RGB32F), or the 8-bit values as floats
uniform sampler2D u_color_map;
uniform sampler2D u_table;       // (N.L, N.H) -> diffuse + specular, clamped to the edge
uniform vec3 u_light_model;
uniform vec3 u_eye_model;

in vec3 v_position;
in vec3 v_normal;
in vec3 v_tangent;
in vec2 v_texcoord;
in vec3 v_light_t;
in vec3 v_view_t;
in vec3 v_half_t;
in float v_ramp;

out vec4 frag_color;

void main() {
    vec3 filtered = texture(u_normal_map, v_texcoord).xyz;
    vec3 material = texture(u_color_map, v_texcoord).rgb;
#ifdef STEP_8BIT
    vec3 normal = filtered;
    float mag = 1.0;
#else
    float mag = length(filtered);
    vec3 normal = mag > 0.0 ? filtered / mag : vec3(0.0, 0.0, 1.0);
#endif
#ifdef STEP_VERTEX
    vec3 l = v_light_t;
    vec3 v = v_view_t;
    vec3 h = v_half_t;
    float s = v_ramp;
#else
    vec3 n = safe_normalize(v_normal);
    vec3 t = safe_normalize(v_tangent - n * dot(n, v_tangent));
    vec3 b = cross(n, t);
    vec3 l = safe_normalize(to_tangent(u_light_model - v_position, t, b, n));
    vec3 v = safe_normalize(to_tangent(u_eye_model - v_position, t, b, n));
    vec3 h = safe_normalize(l + v);
    float s = clamp(8.0 * l.z, 0.0, 1.0);
#endif
#ifdef STEP_TABLE
    float lit = textureLod(u_table, vec2(dot(normal, l), dot(normal, h)), 0.0).r;
#else
    float lit = mag * max(dot(normal, l), 0.0);
    if (u_specular) lit += brdf_specular(l, v, h, normal);
#endif
    float light = u_ambient + s * lit;
    frag_color = vec4(material * u_light_color * min(light, 1.0), 1.0);
}
