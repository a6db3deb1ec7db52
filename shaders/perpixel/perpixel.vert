// `perpixel`: per-pixel normal mapping on the triangle mesh (what a user would write
// today). The vertex stage only passes the model-space position and the tangent
// frame on; L, H and the tangent-space transform are done per pixel.
#include "common/transform.glsl"

in vec3 in_normal;
in vec3 in_tangent;
in vec3 in_binormal;
in vec2 in_texcoord;

out vec3 v_position;
out vec3 v_normal;
out vec3 v_tangent;
// -1 where the UV mapping is mirrored (a model's tangent w), +1 elsewhere (the torus).
flat out float v_handedness;
out vec2 v_texcoord;

void main() {
    transform_vertex();
    v_position = in_position;
    v_normal = in_normal;
    v_tangent = in_tangent;
    v_handedness = dot(cross(in_normal, in_tangent), in_binormal) < 0.0 ? -1.0 : 1.0;
    v_texcoord = in_texcoord;
}
