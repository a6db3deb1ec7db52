// `perpixel`: the article's formula (common/exact_shading.glsl) per pixel on the
// triangle mesh — what a user would write today. Position, frame and texture
// coordinates are interpolated across flat triangles, and the mip level comes from
// the rasteriser's finite differences; `reference` (shaders/reference/) ray-casts
// the analytic torus instead, so the two differ exactly by the mesh's faceting.
#include "common/exact_shading.glsl"

uniform sampler2D u_normal_map;   // RGB32F: tangent-space vectors
uniform sampler2D u_color_map;
uniform vec3 u_light_model;
uniform vec3 u_eye_model;

in vec3 v_position;
in vec3 v_normal;
in vec3 v_tangent;
flat in float v_handedness;
in vec2 v_texcoord;

out vec4 frag_color;

void main() {
    // Per-pixel orthonormal tangent frame (Gram-Schmidt of the interpolated one).
    vec3 n = safe_normalize(v_normal);
    vec3 t = safe_normalize(v_tangent - n * dot(n, v_tangent));
    vec3 b = cross(n, t);
    if (v_handedness < 0.0) b = -b;  // a mirrored mapping: B = w·N×T

    vec3 filtered = texture(u_normal_map, v_texcoord).xyz;
    vec3 material = texture(u_color_map, v_texcoord).rgb;
    frag_color = vec4(shade_exact(to_tangent(u_light_model - v_position, t, b, n),
                                  to_tangent(u_eye_model - v_position, t, b, n),
                                  filtered, material), 1.0);
}
