// lut's error-budget steps (techniques/lut/steps.py): the mesh, and per vertex the
// tangent-space unit L, V and H as lut.vert makes them (for STEP_VERTEX) and the
// self-shadowing ramp s of the vertex.
#include "common/transform.glsl"
#include "common/lighting.glsl"
#include "common/tangent.glsl"

uniform vec3 u_light_model;
uniform vec3 u_eye_model;

in vec3 in_normal;
in vec3 in_tangent;
in vec3 in_binormal;
in vec2 in_texcoord;

out vec3 v_position;
out vec3 v_normal;
out vec3 v_tangent;
out vec2 v_texcoord;
out vec3 v_light_t;
out vec3 v_view_t;
out vec3 v_half_t;
out float v_ramp;

void main() {
    transform_vertex();
    v_position = in_position;
    v_normal = in_normal;
    v_tangent = in_tangent;
    v_texcoord = in_texcoord;
    vec3 l = safe_normalize(u_light_model - in_position);
    vec3 e = safe_normalize(u_eye_model - in_position);
    v_light_t = to_tangent(l, in_tangent, in_binormal, in_normal);
    v_view_t = to_tangent(e, in_tangent, in_binormal, in_normal);
    v_half_t = to_tangent(safe_normalize(l + e), in_tangent, in_binormal, in_normal);
    v_ramp = clamp(8.0 * v_light_t.z, 0.0, 1.0);
}
