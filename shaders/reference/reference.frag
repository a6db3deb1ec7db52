// `reference`: the ground truth. Per pixel, the view ray is intersected with the
// analytic torus (R, r) — no triangles — and the article's formula
// (common/exact_shading.glsl) is evaluated at the exact hit: texture coordinates from
// its exact (u, v), the analytic tangent frame, L and H from the hit point, depth from
// the hit, the mip level from the exact texture-coordinate derivatives (ray
// differentials, so no seam at u = 0 or v = 0). bumpdemo/techniques/reference/technique.py
// explains the uniforms; tests/torus_raycaster.py is an independent NumPy twin.
//
// Numerics. Everything is in torus units (lengths divided by R + r on the CPU), and
// with ARB_gpu_shader_fp64 (REFERENCE_FP64, the default where the context has it)
// the ray set-up and the root are in double: the ray direction is built as
// forward + x·right + y·up from double uniforms (a telephoto view from 1e5 away keeps
// sub-pixel directions), and the ray origin is moved to where the ray enters the
// bounding sphere, so the quartic's coefficients are O(1). Its roots are isolated
// by bracketing — Q'' is a quadratic, so Q' is monotonic between its roots, and Q
// between the roots of Q' — and each bracketed root is polished by Newton's method
// kept inside the bracket: no closed-form quartic formula (ill-conditioned) and no
// iteration count that a grazing ray could exhaust (sphere tracing stalled on rays
// skimming the tube and left holes). In float (no fp64), Q's rounding is about 1e-7
// of O(1) terms while Q ≈ 4R²·2r·δ at a distance δ from the surface, so thin tubes
// (r ≲ 1e-2 of R + r) lose accuracy there: README, Limits.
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

out vec4 frag_color;

#include "reference/modes.glsl"

const int MAX_POLISH = 60;
const float TWO_PI = 6.28318530717958647692;

// The torus' quartic along the ray o + s·d (|d| = 1, torus units):
//   Q(s) = (|p|² + R² − r²)² − 4R²ρ² = F_outer(p) · F_lemon(p),
//   F_outer = (ρ − R)² + z² − r²,  F_lemon = (ρ + R)² + z² − r²,
// as s⁴ + c3·s³ + c2·s² + c1·s + c0. Q > 0 outside the tube and inside the lemon,
// Q < 0 in the tube's body; so the visible crossings (see the culling note above)
// are exactly those where Q falls from + to −.
struct Quartic { real c3, c2, c1, c0; };

Quartic quartic(vec3r o, vec3r d) {
    real b = dot(o, d);
    real k = dot(o, o) + u_R * u_R - u_r * u_r;
    real a2 = dot(d.xy, d.xy);
    real g = dot(o.xy, d.xy);
    real c0 = dot(o.xy, o.xy);
    real R2 = 4.0 * u_R * u_R;
    return Quartic(4.0 * b, 4.0 * b * b + 2.0 * k - R2 * a2, 4.0 * b * k - 2.0 * R2 * g,
                   k * k - R2 * c0);
}

real q0(Quartic q, real s) { return (((s + q.c3) * s + q.c2) * s + q.c1) * s + q.c0; }
real q1(Quartic q, real s) { return ((4.0 * s + 3.0 * q.c3) * s + 2.0 * q.c2) * s + q.c1; }
real q2(Quartic q, real s) { return (12.0 * s + 6.0 * q.c3) * s + 2.0 * q.c2; }

// The root in [lo, hi] of Q (order 0) or Q' (order 1), monotonic there with a sign
// change: Newton's method, every step kept inside the shrinking bracket (bisection
// where Newton would leave it).
real root(Quartic q, int order, real lo, real hi) {
    real f_lo = order == 0 ? q0(q, lo) : q1(q, lo);
    real s = 0.5 * (lo + hi);
    for (int i = 0; i < MAX_POLISH; ++i) {
        real f = order == 0 ? q0(q, s) : q1(q, s);
        if (f == 0.0) break;
        if ((f > 0.0) == (f_lo > 0.0)) { lo = s; f_lo = f; } else { hi = s; }
        real slope = order == 0 ? q1(q, s) : q2(q, s);
        real next = slope != 0.0 ? s - f / slope : 0.5 * (lo + hi);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        bool done = abs(next - s) <= REL_EPS * abs(s) || hi - lo <= REL_EPS * abs(hi);
        s = next;
        if (done) break;
    }
    return s;
}

// The first s in [s0, s1] where Q falls through 0, or −1. The roots are isolated
// first: Q'' is a quadratic (closed form), between its roots Q' is monotonic and its
// roots are bracketed, and between those Q is monotonic — so every interval holds at
// most one root of Q, bracketed by a sign change, also at grazing incidence.
real first_hit(Quartic q, real s0, real s1) {
    real knots[7];
    int n = 0;
    knots[n++] = s0;
    // Q'' = 12s² + 6c3·s + 2c2
    real disc = 36.0 * q.c3 * q.c3 - 96.0 * q.c2;
    real inflect[2];
    int m = 0;
    if (disc > 0.0) {
        real sq = sqrt(disc);
        inflect[0] = (-6.0 * q.c3 - sq) / 24.0;
        inflect[1] = (-6.0 * q.c3 + sq) / 24.0;
        m = 2;
    }
    // Q' is monotonic on [s0, i0], [i0, i1], [i1, s1] (the i inside [s0, s1]).
    real a = s0;
    for (int j = 0; j <= m; ++j) {
        real b = j < m ? clamp(inflect[j], s0, s1) : s1;
        if (b > a) {
            real fa = q1(q, a), fb = q1(q, b);
            if ((fa > 0.0) != (fb > 0.0)) knots[n++] = root(q, 1, a, b);
            a = b;
        }
    }
    knots[n++] = s1;
    for (int j = 0; j + 1 < n; ++j) {
        real lo = knots[j], hi = knots[j + 1];
        if (hi <= lo) continue;
        if (q0(q, lo) > 0.0 && q0(q, hi) <= 0.0) return root(q, 0, lo, hi);
    }
    return real(-1.0);
}

// Where the ray meets the sphere |p| = radius: (t_in, t_out), or t_in > t_out if never.
// The discriminant is r² − |o − (o·d)d|² (the ray's distance from the centre), not
// (o·d)² − |o|² + r²: from 1e8 away the latter cancels two 1e16 terms to O(1).
vec2r sphere(vec3r o, vec3r d, real radius) {
    real b = dot(o, d);
    vec3r perp = o - b * d;
    real disc = radius * radius - dot(perp, perp);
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
    // Solve about the point where the ray enters the bounding sphere, |o| <= 1.
    real shift = max(t0, real(0.0));
    vec3r o = u_eye + shift * d;
    real s = first_hit(quartic(o, d), t0 - shift, t1 - shift);
    if (s < 0.0) discard;
    real t = shift + s;

    vec3r p = o + s * d;
    real rho = length(p.xy);
    // Which sheet: the one whose implicit function vanishes (the other is ≥ 0 there).
    real f_outer = (rho - u_R) * (rho - u_R) + p.z * p.z - u_r * u_r;
    real f_lemon = (rho + u_R) * (rho + u_R) + p.z * p.z - u_r * u_r;
    real sheet = abs(f_outer) <= abs(f_lemon) ? real(1.0) : real(-1.0);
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

#ifdef REFERENCE_MODE
    frag_color = vec4(shade_mode(ReferenceHit(vec3(p), T, B, N, st, dst_dx, dst_dy, -dn)), 1.0);
#else
    vec3 filtered = textureGrad(u_normal_map, st, dst_dx, dst_dy).xyz;
    vec3 material = textureGrad(u_color_map, st, dst_dx, dst_dy).rgb;
    vec3 to_light = vec3(u_light - p);
    vec3 to_eye = -dn;
    frag_color = vec4(shade_exact(to_tangent(to_light, T, B, N), to_tangent(to_eye, T, B, N),
                                  filtered, material), 1.0);
#endif

    real eye_depth = t / dir_len;
    gl_FragDepth = float(0.5 * (real(u_depth.x) - real(u_depth.y) / eye_depth) + 0.5);
}
