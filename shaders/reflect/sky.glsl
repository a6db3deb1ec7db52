// The generated sky (bumpdemo/maps/environment.py's sky() is its float64 twin): blue
// from the horizon to the zenith, brown ground below, a glow and a disc about the sun
// (u_sun: the light's world direction), all lit by the light's colour. World directions.
uniform vec3 u_sun;

const vec3 ZENITH = vec3(0.20, 0.40, 0.80);
const vec3 HORIZON = vec3(0.80, 0.87, 0.96);
const vec3 GROUND_NEAR = vec3(0.55, 0.50, 0.42);
const vec3 GROUND_FAR = vec3(0.27, 0.24, 0.20);
const vec3 SUN_GLOW = vec3(1.0, 0.85, 0.6);
const vec3 SUN_DISC = vec3(1.0, 0.97, 0.9);

vec3 generated_sky(vec3 d) {
    d = normalize(d);
    float up = clamp(d.y, 0.0, 1.0);
    float down = clamp(-d.y, 0.0, 1.0);
    vec3 air = HORIZON + (ZENITH - HORIZON) * (up * (2.0 - up));
    vec3 ground = GROUND_NEAR + (GROUND_FAR - GROUND_NEAR) * (down * (2.0 - down));
    vec3 base = ground + (air - ground) * smoothstep(-0.02, 0.02, d.y);
    float c = dot(d, u_sun);
    float glow = 0.6 * exp(8.0 * (c - 1.0));
    float disc = smoothstep(0.9965, 0.9990, c);
    return clamp((base + glow * SUN_GLOW + disc * SUN_DISC) * u_light_color, 0.0, 1.0);
}
