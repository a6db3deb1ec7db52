// The article's lighting formula, exactly, in float — shared by `perpixel` (on the
// triangle mesh) and `reference` (on the ray-cast analytic torus). bumpdemo/shading/per_pixel.py
// is its NumPy twin; keep them identical:
//
//   C = D_m · D_l · min(1, a + s·mag·max(0, N'·L) + s·max(0, N'·H)^n)
//   s = clamp(8·L_z, 0, 1)            (Kilgard's self-shadowing ramp, unperturbed z)
//
// N' and mag come from a float normal map (filtered float vectors, trilinear over
// box-averaged float mip levels: mag = |filtered vector|, N' = its direction), L and
// H are normalised per pixel, n is a true pow. No cube maps, no 8-bit data, no
// combiners.
#include "common/lighting.glsl"
#include "common/tangent.glsl"

uniform vec3 u_light_color;
uniform float u_ambient;
uniform float u_shininess;
uniform bool u_specular;

float specular_power(float x, float n) {
    // pow(0, 0) is undefined in GLSL; we take 1 like NumPy, and 0^n = 0 for n > 0.
    return x > 0.0 ? pow(x, n) : (n == 0.0 ? 1.0 : 0.0);
}
#if defined(BRDF_MODE) || defined(REFERENCE_BRDF)
#include "common/brdf.glsl"
#endif

// The formula from unit tangent-space L and H, the normal N' and its magnitude mag.
vec3 shade_terms(vec3 l, vec3 h, vec3 normal, float mag, vec3 material) {
    float s = clamp(8.0 * l.z, 0.0, 1.0);
    float light = u_ambient + s * mag * max(dot(normal, l), 0.0);
    if (u_specular) {
        light += s * specular_power(max(dot(normal, h), 0.0), u_shininess);
    }
    return material * u_light_color * min(light, 1.0);
}

// light_t, view_t: tangent-space vectors to the light and the eye (any length);
// filtered: the filtered float normal-map vector; material: the colour texel.
vec3 shade_exact(vec3 light_t, vec3 view_t, vec3 filtered, vec3 material) {
    vec3 l = safe_normalize(light_t);
    vec3 v = safe_normalize(view_t);
    vec3 h = safe_normalize(l + v);
    float mag = length(filtered);
    vec3 normal = mag > 0.0 ? filtered / mag : vec3(0.0, 0.0, 1.0);
#if defined(BRDF_MODE) || defined(REFERENCE_BRDF)
    return shade_brdf(l, v, h, normal, mag, material);
#else
    return shade_terms(l, h, normal, mag, material);
#endif
}
