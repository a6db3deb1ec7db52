// `reference`: the ground truth. Per pixel, the view ray is intersected with the
// analytic torus (R, r) — no triangles — and the article's formula
// (common/exact_shading.glsl) is evaluated at the exact hit: texture coordinates from
// its exact (u, v), the analytic tangent frame, L and H from the hit point, depth from
// the hit, the mip level from the exact texture-coordinate derivatives (ray
// differentials, so no seam at u = 0 or v = 0). bumpdemo/techniques/reference.py
// explains the uniforms; tests/torus_raycaster.py is an independent NumPy twin.
//
// Numerics. Everything is in torus units (lengths divided by R + r on the CPU), and
// with ARB_gpu_shader_fp64 (REFERENCE_FP64, the default where the context has it)
// the ray set-up, the march and the root in double: the ray direction is built as
// forward + x·right + y·up from double uniforms, so a telephoto view from 1e5 away
// keeps sub-pixel directions. The root is found without the quartic (whose float
// coefficients are ill-conditioned): sphere tracing on the exact distance to the
// tube, which is 1-Lipschitz and so never steps over the surface, over-relaxed by
// 1.6 with Keinert et al.'s fall-back; a sign change brackets the root, which
// Newton's method on the distance, guarded by bisection, polishes.
//
// Culling, as the mesh techniques' back-face culling: the surface is two sheets,
//   outer  g1 = |(ρ − R, z)| − r = 0   (the whole torus for R ≥ r; the spindle's apple)
//   lemon  g2 = |(ρ + R, z)| − r = 0   (only for R < r: the spindle's inner lemon)
// and a sheet is drawn where its mesh triangles face the eye: the outer sheet where
// the ray enters it (g1: + → −; its triangles wind with the outward normal), the
// lemon where the ray leaves it (g2: − → +; its triangles wind against N, facing the
// lemon's inside). So from inside the tube its near wall is invisible and the rest
// of the torus shows, and the lemon is seen only from inside it — as on the mesh.
#ifdef REFERENCE_FP64
#extension GL_ARB_gpu_shader_fp64 : require
#define real double
#define vec2r dvec2
#define vec3r dvec3
const double REL_EPS = 4e-16;
#else
#define real float
#define vec2r vec2
#define vec3r vec3
const float REL_EPS = 2e-7;
#endif
#include "common/exact_shading.glsl"

uniform sampler2D u_normal_map;   // RGB32F: tangent-space vectors, float mips
uniform sampler2D u_color_map;

uniform real u_R;                 // major radius / (R + r)
uniform real u_r;                 // tube radius / (R + r)
uniform vec3r u_eye;              // camera, model space, torus units
uniform vec3r u_forward;          // view axis (unit), model space
uniform vec3r u_right;            // model-space step of the ray direction per pixel in x
uniform vec3r u_up;               // ... and per pixel in y
uniform vec2 u_center;            // viewport centre in window coordinates
uniform vec2 u_clip;              // near and far plane distances, torus units
uniform vec2 u_depth;             // z_ndc = u_depth.x − u_depth.y / eye depth (torus units)
uniform vec3r u_light;            // light, model space, torus units
uniform vec2 u_repeat;            // texture repeats along u and v
uniform real u_min_step;          // smallest march step, relative to the pixel footprint

out vec4 frag_color;

const int MAX_STEPS = 512;
const int MAX_POLISH = 60;
const float OVER_RELAX = 1.6;
const float TWO_PI = 6.28318530717958647692;

// The signed distances to the outer sheet and to the lemon's circle (see above).
real g_outer(vec3r p) { return length(vec2r(length(p.xy) - u_R, p.z)) - u_r; }
real g_lemon(vec3r p) { return length(vec2r(length(p.xy) + u_R, p.z)) - u_r; }

// 0: outside the tube; 1: in the tube's body; 2: in the lemon (spindle only).
int region(real a, real b) { return b <= 0.0 ? 2 : (a <= 0.0 ? 1 : 0); }

// d/dt of g along the ray direction d (sheet: +1 outer, −1 lemon).
real g_slope(vec3r p, vec3r d, real sheet) {
    real rho = length(p.xy);
    vec2r radial = rho > 0.0 ? p.xy / rho : vec2r(1.0, 0.0);
    vec2r q = vec2r(rho + sheet * -u_R, p.z);
    real len = length(q);
    if (len <= 0.0) return real(0.0);
    return (q.x * dot(radial, d.xy) + q.y * d.z) / len;
}

real g_sheet(vec3r p, real sheet) { return sheet > 0.0 ? g_outer(p) : g_lemon(p); }

// The root of g_sheet in [lo, hi] (sign change bracketed): Newton, guarded by bisection.
real polish(vec3r o, vec3r d, real lo, real hi, real sheet) {
    real g_lo = g_sheet(o + lo * d, sheet);
    real t = 0.5 * (lo + hi);
    for (int i = 0; i < MAX_POLISH; ++i) {
        vec3r p = o + t * d;
        real g = g_sheet(p, sheet);
        if (g == 0.0) break;
        if ((g > 0.0) == (g_lo > 0.0)) { lo = t; g_lo = g; } else { hi = t; }
        real slope = g_slope(p, d, sheet);
        real next = slope != 0.0 ? t - g / slope : 0.5 * (lo + hi);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        bool done = abs(next - t) <= REL_EPS * abs(t) || hi - lo <= REL_EPS * abs(hi);
        t = next;
        if (done) break;
    }
    return t;
}

// Marches the ray o + t·d (d unit) over [t0, t1]; returns the hit's t, or −1, and
// which sheet was hit (+1 outer, −1 lemon). footprint: a pixel's width per unit t.
real march(vec3r o, vec3r d, real t0, real t1, real footprint, out real sheet) {
    sheet = 1.0;
    real t = t0;
    vec3r p = o + t * d;
    int reg = region(g_outer(p), g_lemon(p));
    real prev_t = t;
    real prev_dist = 0.0;
    real omega = OVER_RELAX;
    for (int i = 0; i < MAX_STEPS; ++i) {
        p = o + t * d;
        real a = g_outer(p);
        real b = g_lemon(p);
        int now = region(a, b);
        if (now != reg) {   // a sign change: the step [prev_t, t] brackets a sheet
            if (reg == 0) { sheet = 1.0; return polish(o, d, prev_t, t, 1.0); }
            if (reg == 2) { sheet = -1.0; return polish(o, d, prev_t, t, -1.0); }
            reg = now;      // body → outside, body → lemon: a back face, culled
        }
        real dist = min(abs(a), abs(b));   // no boundary within this radius of p
        // An over-relaxed step whose sphere misses the last one may have skipped a
        // sliver of surface: go back to the plain step, and stay plain.
        if (omega > 1.0 && i > 0 && prev_dist + dist < t - prev_t) {
            t = prev_t + prev_dist;
            omega = 1.0;
            continue;
        }
        real min_step = u_min_step * footprint * t + REL_EPS * (abs(t) + 1.0);
        prev_t = t;
        prev_dist = dist;
        t += max(omega * dist, min_step);
        if (t > t1) {
            if (omega == 1.0) return real(-1.0);
            t = prev_t + prev_dist;
            omega = 1.0;
        }
    }
    return real(-1.0);
}

// Where the ray meets the sphere |p| = radius: (t_in, t_out), or t_in > t_out if never.
vec2r sphere(vec3r o, vec3r d, real radius) {
    real b = dot(o, d);
    real c = dot(o, o) - radius * radius;
    real disc = b * b - c;
    if (disc < 0.0) return vec2r(1.0, -1.0);
    real s = sqrt(disc);
    return vec2r(-b - s, -b + s);
}

void main() {
    vec3r dir = u_forward + real(gl_FragCoord.x - u_center.x) * u_right
                + real(gl_FragCoord.y - u_center.y) * u_up;
    real dir_len = length(dir);
    vec3r d = dir / dir_len;
    // t along the unit d; the eye depth is t / dir_len (dir·forward = 1).
    vec2r span = sphere(u_eye, d, 1.0 + 1e-6);
    real t0 = max(span.x, real(u_clip.x) * dir_len);
    real t1 = min(span.y, real(u_clip.y) * dir_len);
    if (t0 > t1) discard;
    real footprint = length(u_right) / dir_len;   // pixel size per unit t
    real sheet;
    real t = march(u_eye, d, t0, t1, footprint, sheet);
    if (t < 0.0) discard;

    vec3r p = u_eye + t * d;
    real rho = length(p.xy);
    vec2r radial = rho > 0.0 ? p.xy / rho : vec2r(1.0, 0.0);
    // The mesh's (u, v): outer sheet P(u, v) directly; the lemon's points belong to
    // ring radius R + r·cos v < 0, i.e. to the mesh's u = azimuth − π.
    vec2r across = vec2r(rho - sheet * u_R, p.z);        // from the circle, in (ρ, z)
    vec2 cs = vec2(normalize(across));                   // (|cos v|·sign, sin v)
    vec2 ring = vec2(radial) * float(sheet);             // (cos u, sin u)
    float cos_v = cs.x * float(sheet);
    float sin_v = cs.y;
    vec3 T = vec3(-ring.y, ring.x, 0.0);
    vec3 N = vec3(cos_v * ring, sin_v);
    vec3 B = cross(N, T);
    float u = atan(ring.y, ring.x);
    float v = atan(sin_v, cos_v);
    u = u < 0.0 ? u + TWO_PI : u;
    v = v < 0.0 ? v + TWO_PI : v;
    vec2 st = vec2(u, v) / TWO_PI * u_repeat;

    // Texture-coordinate derivatives from ray differentials: the hit moves in the
    // tangent plane by dp = t·(dD − D·(n·dD)/(n·D)) per pixel (D = unit ray, dD its
    // change per pixel); du = T·dp / (R + r·cos v), dv = B·dp / r.
    vec3 dn = vec3(d);
    vec3 dDx = vec3((u_right - d * dot(d, u_right)) / dir_len);
    vec3 dDy = vec3((u_up - d * dot(d, u_up)) / dir_len);
    float n_d = dot(N, dn);
    n_d = abs(n_d) < 1e-6 ? (n_d < 0.0 ? -1e-6 : 1e-6) : n_d;
    vec3 dpx = float(t) * (dDx - dn * (dot(N, dDx) / n_d));
    vec3 dpy = float(t) * (dDy - dn * (dot(N, dDy) / n_d));
    float ring_radius = float(u_R) + float(u_r) * cos_v;
    ring_radius = abs(ring_radius) < 1e-12 ? 1e-12 : ring_radius;
    vec2 scale = u_repeat / TWO_PI;
    vec2 dst_dx = scale * vec2(dot(T, dpx) / ring_radius, dot(B, dpx) / float(u_r));
    vec2 dst_dy = scale * vec2(dot(T, dpy) / ring_radius, dot(B, dpy) / float(u_r));

    vec3 filtered = textureGrad(u_normal_map, st, dst_dx, dst_dy).xyz;
    vec3 material = textureGrad(u_color_map, st, dst_dx, dst_dy).rgb;
    mat3 to_tangent = transpose(mat3(T, B, N));
    vec3 to_light = vec3(u_light - p);
    vec3 to_eye = -dn;
    frag_color = vec4(shade_exact(to_tangent * to_light, to_tangent * to_eye,
                                  filtered, material), 1.0);

    real eye_depth = t / dir_len;
    gl_FragDepth = float(0.5 * (real(u_depth.x) - real(u_depth.y) / eye_depth) + 0.5);
}
