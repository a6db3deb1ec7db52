// `dot3`: the per-vertex half of the article's first program. The light comes in
// model space (inverse model-view, on the CPU); per vertex L = light − vertex and
// H = normalize(normalize(L) + normalize(eye − vertex)) (Kilgard), both rotated into
// tangent space by dotting with T, B, N. They leave as texture coordinates for the
// normalisation cube map (units 1 and 2), or, with the cube map off, as
// range-compressed primary/secondary colours that the rasteriser interpolates
// unnormalised. Only what the combiner setup reads is computed (NEED_* defines):
// with specular off, H is neither computed nor interpolated.
#include "common/transform.glsl"
#include "common/lighting.glsl"

uniform vec3 u_light_model;
uniform vec3 u_eye_model;

in vec3 in_normal;
in vec3 in_tangent;
in vec3 in_binormal;
in vec2 in_texcoord;

// TEXCOORD<i> names what unit i's coordinates carry: uv, light_t or half_t
// (bumpdemo.techniques.dot3.program's texcoord_sources); undefined = the unit is unused.
#ifdef TEXCOORD0
out vec4 v_texcoord0;
#endif
#ifdef TEXCOORD1
out vec4 v_texcoord1;
#endif
#ifdef TEXCOORD2
out vec4 v_texcoord2;
#endif
#ifdef TEXCOORD3
out vec4 v_texcoord3;
#endif
#if NEED_PRIMARY
out vec4 v_primary;     // 0.5 + 0.5·normalize(L): cube map off
#endif
#if NEED_SECONDARY
out vec4 v_secondary;   // 0.5 + 0.5·normalize(H): cube map off
#endif

vec3 to_tangent(vec3 v) {
    return vec3(dot(v, in_tangent), dot(v, in_binormal), dot(v, in_normal));
}

void main() {
    transform_vertex();
    vec4 uv = vec4(in_texcoord, 0.0, 1.0);
#if NEED_L
    vec3 l_model = u_light_model - in_position;
    vec4 light_t = vec4(to_tangent(l_model), 1.0);   // L = light − vertex, unnormalised
#endif
#if NEED_H
    vec3 h_model = safe_normalize(safe_normalize(u_light_model - in_position)
                                  + safe_normalize(u_eye_model - in_position));
    vec4 half_t = vec4(to_tangent(h_model), 1.0);
#endif
#ifdef TEXCOORD0
    v_texcoord0 = TEXCOORD0;
#endif
#ifdef TEXCOORD1
    v_texcoord1 = TEXCOORD1;
#endif
#ifdef TEXCOORD2
    v_texcoord2 = TEXCOORD2;
#endif
#ifdef TEXCOORD3
    v_texcoord3 = TEXCOORD3;
#endif
#if NEED_PRIMARY
    v_primary = vec4(0.5 + 0.5 * safe_normalize(light_t.xyz), 1.0);
#endif
#if NEED_SECONDARY
    v_secondary = vec4(0.5 + 0.5 * safe_normalize(half_t.xyz), 1.0);
#endif
}
