// `reflect`: the vertex half of bumpy shiny reflection, as period demos fed
// DOT_PRODUCT x2 + DOT_PRODUCT_REFLECT_CUBE_MAP: unit 0 the normal map's uv; units 1-3
// row k of the tangent-to-world matrix (T, B, N rotated by the model matrix) with
// q = the k-th component of the world-space vector to the eye, so the stages compute
// the world normal N = M·(T B N)·n' and reflect E about it. Primary colour: the unit
// tangent-space light vector, range-compressed (the combiners' diffuse dot3);
// secondary: the Fresnel-like weight F = F0 + (1 − F0)(1 − N·E)⁵ of the vertex normal.
#include "common/transform.glsl"
#include "common/lighting.glsl"
#include "common/tangent.glsl"

uniform vec3 u_light_model;
uniform vec3 u_eye_model;
uniform mat3 u_model_to_world;
uniform float u_fresnel_base;

in vec3 in_normal;
in vec3 in_tangent;
in vec3 in_binormal;
in vec2 in_texcoord;

TEXCOORD_OUTPUTS
out vec4 v_primary;
out vec4 v_secondary;

void main() {
    transform_vertex();
    vec3 e_model = u_eye_model - in_position;
    mat3 to_world = u_model_to_world * mat3(in_tangent, in_binormal, in_normal);
    vec3 e_world = u_model_to_world * e_model;
    vec4 uv = vec4(in_texcoord, 0.0, 1.0);
    vec4 row0 = vec4(to_world[0][0], to_world[1][0], to_world[2][0], e_world.x);
    vec4 row1 = vec4(to_world[0][1], to_world[1][1], to_world[2][1], e_world.y);
    vec4 row2 = vec4(to_world[0][2], to_world[1][2], to_world[2][2], e_world.z);
    TEXCOORD_ASSIGNMENTS
    vec3 l_t = to_tangent(safe_normalize(u_light_model - in_position), in_tangent,
                          in_binormal, in_normal);
    v_primary = vec4(0.5 * l_t + 0.5, 1.0);
    float facing = clamp(dot(in_normal, safe_normalize(e_model)), 0.0, 1.0);
    float f = u_fresnel_base + (1.0 - u_fresnel_base) * pow(1.0 - facing, 5.0);
    v_secondary = vec4(vec3(f), 0.0);
}
