// The BRDFs of reference's brdf mode (and of lut's budget steps), exactly, in float;
// bumpdemo/maps/brdf_tables.py is the NumPy twin: keep them identical. Included by
// common/exact_shading.glsl where BRDF_MODE is defined, after its uniforms.
//   blinn:          spec = sat(N.H)^n
//   cook-torrance:  spec = pi D F G / (4 N.V), Beckmann D, Schlick F, V-cavity G
// BRDF_TABLE_VARIABLES: the table's two-variable form (N.V = N.L, V.H = N.L / N.H).

uniform int u_brdf;         // 0 blinn, 1 cook-torrance
uniform float u_roughness;  // Beckmann m

const float FRESNEL_F0 = 0.6;  // maps/brdf_tables.py FRESNEL_F0
const float PI = 3.14159265358979;

float cook_torrance(float nl, float nv, float nh, float vh, float m) {
    if (nl <= 0.0 || nv <= 0.0 || nh <= 0.0) return 0.0;
    float c = min(nh, 1.0);
    float v = clamp(vh, 1e-12, 1.0);
    float m2 = m * m;
    float d = exp((c * c - 1.0) / (m2 * c * c)) / (PI * m2 * c * c * c * c);
    float f = FRESNEL_F0 + (1.0 - FRESNEL_F0) * pow(1.0 - v, 5.0);
    float g = min(1.0, min(2.0 * c * nv / v, 2.0 * c * nl / v));
    return PI * d * f * g / (4.0 * nv);
}

float brdf_specular(vec3 l, vec3 v, vec3 h, vec3 normal) {
    float nl = dot(normal, l);
    float nh = dot(normal, h);
    if (u_brdf == 0) return specular_power(clamp(nh, 0.0, 1.0), u_shininess);
#ifdef BRDF_TABLE_VARIABLES
    float vh = min(1.0, max(nl, 0.0) / (nh > 0.0 ? nh : 1.0));
    return cook_torrance(nl, nl, nh, vh, u_roughness);
#else
    return cook_torrance(nl, dot(normal, v), nh, dot(v, h), u_roughness);
#endif
}

// shade_terms with the BRDF's specular term.
vec3 shade_brdf(vec3 l, vec3 v, vec3 h, vec3 normal, float mag, vec3 material) {
    float s = clamp(8.0 * l.z, 0.0, 1.0);
    float light = u_ambient + s * mag * max(dot(normal, l), 0.0);
    if (u_specular) {
        light += s * brdf_specular(l, v, h, normal);
    }
    return material * u_light_color * min(light, 1.0);
}
