// The reference's mode "offset" (bumpdemo/techniques/reference/offset.py): what `embm`
// approximates, exactly, at the ray-cast hit: the environment (the generated sky of
// reflect/sky.glsl, or the given map's float texels, as the mirror mode reads it) along the true mirror reflection R = D − 2N(N·D) of the eye ray D off the bumped
// normal N (the float normal map's filtered vector in the exact frame); times
// clamp(bias + scale·n_z) in the luminance form. u_offset_step makes embm's
// approximations one at a time (the error budget's steps; 0: none):
//   1 the environment from the 8-bit sphere map at the reflection's exact coordinates
//   2 first-order offset: texgen(N) + J·tilt with J the true per-pixel 2×2 Jacobian
//   3 J replaced by embm's one matrix (no rotation into each pixel's tangent frame)
//   4 the tilt from the normal map's base level (no mipmaps, as the DSDT is read)
//   5 the tilt (and MAG) from the 8-bit DSDT map
// tilt = (x/z, y/z) of the filtered normal: the tangent-plane slope the DSDT encodes.
#include "reflect/sky.glsl"

uniform samplerCube u_environment;    // RGB32F faces, level 0 (u_sky off)
uniform bool u_sky;
uniform mat3 u_model_to_world;
uniform mat3 u_model_to_eye;
uniform int u_offset_step;
uniform bool u_luminance;
uniform float u_lum_scale;
uniform float u_lum_bias;
uniform mat2 u_offset_matrix;   // embm's M (GL's a1 a2 | a3 a4)
uniform float u_tilt_gain;      // bump scale × the DSDT map's slope: tilt = gain · (ds, dt)
uniform sampler2D u_sphere;
uniform sampler2D u_dsdt;

vec2 sphere_st(vec3 r_eye) {
    float m = max(2.0 * sqrt(r_eye.x * r_eye.x + r_eye.y * r_eye.y
                             + (r_eye.z + 1.0) * (r_eye.z + 1.0)), 1e-30);
    return r_eye.xy / m + 0.5;
}

// GL_SPHERE_MAP's (s, t) for the unit model-space eye ray `ray` off the normal `n`.
vec2 texgen(vec3 ray, vec3 n) {
    vec3 nn = normalize(n);
    return sphere_st(u_model_to_eye * (ray - 2.0 * nn * dot(nn, ray)));
}

vec3 environment_along(vec3 world) {
    return u_sky ? generated_sky(world) : textureLod(u_environment, world, 0.0).rgb;
}

vec3 shade_mode(ReferenceHit hit) {
    vec3 ray = -hit.to_eye;
    vec3 f = u_offset_step >= 4 ? textureLod(u_normal_map, hit.st, 0.0).xyz
                                : textureGrad(u_normal_map, hit.st, hit.dst_dx, hit.dst_dy).xyz;
    float len = length(f);
    vec3 n_t = len > 0.0 ? f / len : vec3(0.0, 0.0, 1.0);
    float mag = n_t.z;
    vec2 tilt = n_t.xy / max(n_t.z, 1e-6);
    if (u_offset_step >= 5) {
        vec4 texel = textureLod(u_dsdt, hit.st, 0.0);
        tilt = u_tilt_gain * texel.xy;
        mag = texel.z;
    }
    vec3 bumped = normalize(hit.T * n_t.x + hit.B * n_t.y + hit.N * n_t.z);
    vec3 color;
    if (u_offset_step == 0) {
        color = environment_along(u_model_to_world * (ray - 2.0 * bumped * dot(bumped, ray)));
    } else {
        vec2 lookup;
        if (u_offset_step == 1) {
            lookup = texgen(ray, bumped);
        } else if (u_offset_step == 2) {
            const float h = 1e-3;
            vec2 jt = (texgen(ray, hit.N + h * hit.T) - texgen(ray, hit.N - h * hit.T)) / (2.0 * h);
            vec2 jb = (texgen(ray, hit.N + h * hit.B) - texgen(ray, hit.N - h * hit.B)) / (2.0 * h);
            lookup = texgen(ray, hit.N) + mat2(jt, jb) * tilt;
        } else {
            vec2 d = u_tilt_gain != 0.0 ? tilt / u_tilt_gain : vec2(0.0);
            lookup = texgen(ray, hit.N) + u_offset_matrix * d;
        }
        color = textureLod(u_sphere, lookup, 0.0).rgb;
    }
    if (u_luminance) {
        color = clamp(clamp(u_lum_bias + u_lum_scale * mag, 0.0, 1.0) * color, 0.0, 1.0);
    }
    return color;
}
