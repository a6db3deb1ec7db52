// `reference`: the bounding proxy. One quad over the torus' screen-space bounds
// (u_bounds: x0, y0, x1, y1 in NDC, computed on the CPU from the projected bounding
// box, the whole viewport when the camera is near or inside it). Every fragment
// casts its own ray at the analytic torus (reference.frag); nothing here is the
// torus' geometry.
uniform vec4 u_bounds;

const vec2 CORNERS[4] = vec2[4](vec2(0.0, 0.0), vec2(1.0, 0.0), vec2(0.0, 1.0),
                                vec2(1.0, 1.0));

void main() {
    vec2 c = CORNERS[gl_VertexID];
    gl_Position = vec4(mix(u_bounds.xy, u_bounds.zw, c), 0.0, 1.0);
}
