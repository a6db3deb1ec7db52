// `perpixel`: per-pixel normal mapping on the triangle mesh (what a user would write
// today). The vertex stage only passes the model-space position and the tangent
// frame on; L, H and the tangent-space transform are done per pixel.
#include "common/transform.glsl"

in vec3 in_normal;
in vec3 in_tangent;
in vec2 in_texcoord;

out vec3 v_position;
out vec3 v_normal;
out vec3 v_tangent;
out vec2 v_texcoord;

void main() {
    transform_vertex();
    v_position = in_position;
    v_normal = in_normal;
    v_tangent = in_tangent;
    v_texcoord = in_texcoord;
}
