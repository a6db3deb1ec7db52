// The error budget's steps of `reflect` (bumpdemo/techniques/reflect/steps.py): reflect's
// vertex half (reflect.vert: the tangent-to-world rows and the eye vector in units 1-3,
// the per-vertex light vector and Fresnel weight) with the mirror's formula per pixel in
// float, each of reflect's approximations switched on by a define:
//   STEP_VERTEX_FRESNEL  F from the vertex normal (secondary colour), not the bumped one
//   STEP_8BIT            the 8-bit normal map (expanded), not the float one
//   STEP_CUBE            the environment's 8-bit cube map at level 0, not the sky itself
// Always approximate (the first step): the mesh, its interpolated frame, per-vertex L.
uniform vec3 u_light_color;
uniform float u_ambient;
uniform vec3 u_reflect_color;
uniform float u_fresnel_base;
uniform sampler2D u_normal_map;
uniform samplerCube u_environment;

#include "reflect/sky.glsl"

in vec4 v_texcoord0;
in vec4 v_texcoord1;
in vec4 v_texcoord2;
in vec4 v_texcoord3;
in vec4 v_primary;
in vec4 v_secondary;
out vec4 frag_color;

void main() {
#if STEP_8BIT
    vec3 n = 2.0 * texture(u_normal_map, v_texcoord0.xy).rgb - 1.0;
#else
    vec3 filtered = texture(u_normal_map, v_texcoord0.xy).xyz;
    float mag = length(filtered);
    vec3 n = mag > 0.0 ? filtered / mag : vec3(0.0, 0.0, 1.0);
#endif
    vec3 normal = vec3(dot(v_texcoord1.xyz, n), dot(v_texcoord2.xyz, n), dot(v_texcoord3.xyz, n));
    vec3 e = vec3(v_texcoord1.w, v_texcoord2.w, v_texcoord3.w);
    vec3 r = 2.0 * dot(normal, e) / dot(normal, normal) * normal - e;
#if STEP_CUBE
    vec3 env = textureLod(u_environment, r, 0.0).rgb;
#else
    vec3 env = generated_sky(r);
#endif
#if STEP_VERTEX_FRESNEL
    float f = v_secondary.r;
#else
    float facing = clamp(dot(normalize(normal), normalize(e)), 0.0, 1.0);
    float f = u_fresnel_base + (1.0 - u_fresnel_base) * pow(1.0 - facing, 5.0);
#endif
    vec3 l = 2.0 * v_primary.rgb - 1.0;
    vec3 diffuse = u_reflect_color * u_light_color * (u_ambient + max(dot(n, l), 0.0));
    frag_color = vec4(mix(diffuse, env, f), 1.0);
}
