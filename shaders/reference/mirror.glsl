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
uniform vec3 u_sun;                   // the sky's sun: the light's world direction
uniform vec3 u_reflect_color;
uniform float u_fresnel_base;

const vec3 ZENITH = vec3(0.20, 0.40, 0.80);
const vec3 HORIZON = vec3(0.80, 0.87, 0.96);
const vec3 GROUND_NEAR = vec3(0.55, 0.50, 0.42);
const vec3 GROUND_FAR = vec3(0.27, 0.24, 0.20);
const vec3 SUN_GLOW = vec3(1.0, 0.85, 0.6);
const vec3 SUN_DISC = vec3(1.0, 0.97, 0.9);

vec3 generated_sky(vec3 d) {
    d = normalize(d);
    float up = clamp(d.y, 0.0, 1.0);
    float down = clamp(-d.y, 0.0, 1.0);
    vec3 air = HORIZON + (ZENITH - HORIZON) * (up * (2.0 - up));
    vec3 ground = GROUND_NEAR + (GROUND_FAR - GROUND_NEAR) * (down * (2.0 - down));
    vec3 base = ground + (air - ground) * smoothstep(-0.02, 0.02, d.y);
    float c = dot(d, u_sun);
    float glow = 0.6 * exp(8.0 * (c - 1.0));
    float disc = smoothstep(0.9965, 0.9990, c);
    return clamp((base + glow * SUN_GLOW + disc * SUN_DISC) * u_light_color, 0.0, 1.0);
}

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
