// The reference's modes besides "exact" (bumpdemo/techniques/reference/mode.py): with
// REFERENCE_MODE defined, reference.frag hands the exact hit to the mode's
// shade_mode(ReferenceHit) instead of the exact formula. Everything is model space and
// torus units; st and its derivatives are the exact texture coordinates.
#ifdef REFERENCE_MODE
struct ReferenceHit {
    vec3 p;                       // the hit point
    vec3 T, B, N;                 // the analytic tangent frame (unit)
    vec2 st, dst_dx, dst_dy;      // texture coordinates and their per-pixel derivatives
    vec3 to_eye;                  // unit vector from the hit to the eye
};
#ifdef REFERENCE_MIRROR
#include "reference/mirror.glsl"
#endif
#ifdef REFERENCE_OFFSET
#include "embm/offset_mode.glsl"
#endif
#ifdef REFERENCE_BRDF
#include "reference/brdf.glsl"
#endif
//
#endif
