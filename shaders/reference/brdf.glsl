// reference_mode=brdf (bumpdemo/techniques/reference/brdf.py): the exact mode's formula
// at the exact hit with the exact BRDF's specular term (common/brdf.glsl, included by
// common/exact_shading.glsl where REFERENCE_BRDF is defined): lut's exact counterpart.
vec3 shade_mode(ReferenceHit hit) {
    vec3 filtered = textureGrad(u_normal_map, hit.st, hit.dst_dx, hit.dst_dy).xyz;
    vec3 material = textureGrad(u_color_map, hit.st, hit.dst_dx, hit.dst_dy).rgb;
    vec3 to_light = vec3(u_light) - hit.p;
    return shade_exact(to_tangent(to_light, hit.T, hit.B, hit.N),
                       to_tangent(hit.to_eye, hit.T, hit.B, hit.N), filtered, material);
}
