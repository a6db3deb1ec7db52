// Small helpers shared by the lighting shaders.

// normalize() of a zero vector is undefined in GLSL; the demo's light may sit
// exactly on a vertex. This returns 0 there — and for any v whose components are all
// below 1e-15, which is rounding noise at the scenes' scales (Scene keeps lengths
// >= 1e-9) — like bumpdemo.shading.per_vertex.safe_normalize. v is first divided by its largest
// component, so |v|² cannot overflow: a light at 1e30 gave |L|² = inf and L = 0.
vec3 safe_normalize(vec3 v) {
    float m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    if (m <= 1e-15) {
        return vec3(0.0);
    }
    vec3 u = v / m;
    return u * inversesqrt(dot(u, u));
}

// OpenGL 1.x fixed-function lighting for one positional light, white material,
// no specular: clamp(D_l * (ambient + max(0, N.L)), 0, 1). Evaluated per vertex
// (Gouraud), like glEnable(GL_LIGHTING). Model space: same dot products as eye
// space because the model-view matrix is a rotation and translation.
vec3 fixed_function_light(vec3 position, vec3 normal, vec3 light_pos, vec3 light_color,
                          float ambient) {
    vec3 l = safe_normalize(light_pos - position);
    float diffuse = max(dot(normal, l), 0.0);
    return clamp(light_color * (ambient + diffuse), 0.0, 1.0);
}
