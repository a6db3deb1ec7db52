// The reference's `offset` mode (bumpdemo/techniques/reference/offset.py splices this in
// front of reference.frag's main and calls offset_shade at the hit). u_offset_step picks
// how much of embm's approximation it makes (0: none, the true mirror reflection):
//   1 the environment from the 8-bit sphere map at the reflection's exact coordinates
//   2 first-order offset: texgen(N) + J·tilt with J the true per-pixel 2×2 Jacobian
//   3 J replaced by the one constant matrix (no rotation into each pixel's frame)
//   4 the tilt from the base level (no mipmaps, as the DSDT unit reads it)
//   5 the tilt (and MAG) from the 8-bit DSDT map
// tilt = (x/z, y/z) of the filtered normal: the tangent-plane slope the DSDT encodes.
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

vec3 offset_shade(vec3 T, vec3 B, vec3 N, vec3 ray, vec2 st, vec3 filtered) {
    vec3 f = u_offset_step >= 4 ? textureLod(u_normal_map, st, 0.0).xyz : filtered;
    float len = length(f);
    vec3 n_t = len > 0.0 ? f / len : vec3(0.0, 0.0, 1.0);
    float mag = n_t.z;
    vec2 tilt = n_t.xy / max(n_t.z, 1e-6);
    if (u_offset_step >= 5) {
        vec4 texel = textureLod(u_dsdt, st, 0.0);
        tilt = u_tilt_gain * texel.xy;
        mag = texel.z;
    }
    vec3 bumped = normalize(T * n_t.x + B * n_t.y + N * n_t.z);
    vec3 color;
    if (u_offset_step == 0) {
        color = environment(u_model_to_world * (ray - 2.0 * bumped * dot(bumped, ray)));
    } else {
        vec2 lookup;
        if (u_offset_step == 1) {
            lookup = texgen(ray, bumped);
        } else if (u_offset_step == 2) {
            const float h = 1e-3;
            vec2 jt = (texgen(ray, N + h * T) - texgen(ray, N - h * T)) / (2.0 * h);
            vec2 jb = (texgen(ray, N + h * B) - texgen(ray, N - h * B)) / (2.0 * h);
            lookup = texgen(ray, N) + mat2(jt, jb) * tilt;
        } else {
            vec2 d = u_tilt_gain != 0.0 ? tilt / u_tilt_gain : vec2(0.0);
            lookup = texgen(ray, N) + u_offset_matrix * d;
        }
        color = textureLod(u_sphere, lookup, 0.0).rgb;
    }
    if (u_luminance) {
        color = clamp(clamp(u_lum_bias + u_lum_scale * mag, 0.0, 1.0) * color, 0.0, 1.0);
    }
    return color;
}
