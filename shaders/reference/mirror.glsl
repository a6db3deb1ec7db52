// `reference` mode "mirror" (bumpdemo/techniques/reference/mirror.py): what `reflect`
// and `embm` approximate, exactly, at the ray-cast hit. The bumped normal is the float
// normal map's filtered vector in the exact tangent frame; the eye vector is the true
// one from the hit; the environment (at infinity, world directions) is looked up along
// the exact reflection R = 2(N·E)N − E, the generated sky evaluated analytically
// (maps/environment.py's sky(), its NumPy twin) or a given map's float texels:
//   C = (1 − F)·c_d·L_c·(a + max(N·L, 0)) + F·env(R),  F = F0 + (1 − F0)(1 − N·E)⁵
// (the generated sky is lit by the light's colour L_c too)
uniform samplerCube u_environment;    // RGB32F faces, level 0 (u_sky off)
uniform bool u_sky;
uniform mat3 u_model_to_world;
uniform vec3 u_reflect_color;
uniform float u_fresnel_base;

#include "reflect/sky.glsl"

vec3 shade_mode(ReferenceHit hit) {
    vec3 filtered = textureGrad(u_normal_map, hit.st, hit.dst_dx, hit.dst_dy).xyz;
    float mag = length(filtered);
    vec3 n = mag > 0.0 ? filtered / mag : vec3(0.0, 0.0, 1.0);
    vec3 nb = normalize(n.x * hit.T + n.y * hit.B + n.z * hit.N);
    vec3 e = hit.to_eye;
    vec3 l = safe_normalize(vec3(u_light) - hit.p);
    float ne = dot(nb, e);
    vec3 world = u_model_to_world * (2.0 * ne * nb - e);
    vec3 env = u_sky ? generated_sky(world) : textureLod(u_environment, world, 0.0).rgb;
    float f = u_fresnel_base + (1.0 - u_fresnel_base) * pow(1.0 - clamp(ne, 0.0, 1.0), 5.0);
    vec3 diffuse = u_reflect_color * u_light_color * (u_ambient + max(dot(nb, l), 0.0));
    return mix(diffuse, env, f);
}
