// embm's environment (bumpdemo/maps/sphere_env.py's `environment`, the same function):
// a sky from horizon to zenith over a ground darkening toward the nadir, blended by a
// smoothstep across the horizon band, plus the light's glow exp((cos θ − 1)/width).
const vec3 ENV_ZENITH = vec3(0.18, 0.36, 0.78);
const vec3 ENV_HORIZON = vec3(0.80, 0.86, 0.95);
const vec3 ENV_GROUND_NEAR = vec3(0.42, 0.36, 0.28);
const vec3 ENV_GROUND_FAR = vec3(0.10, 0.09, 0.08);
const float ENV_HORIZON_BAND = 0.05;
const float ENV_SUN_WIDTH = 0.004;

uniform vec3 u_env_light_dir;    // world direction to the light (unit)
uniform vec3 u_env_light_color;

vec3 environment(vec3 d) {
    float up = clamp(d.y, 0.0, 1.0);
    float down = clamp(-d.y, 0.0, 1.0);
    vec3 sky = ENV_HORIZON + (ENV_ZENITH - ENV_HORIZON) * up;
    vec3 ground = ENV_GROUND_NEAR + (ENV_GROUND_FAR - ENV_GROUND_NEAR) * down;
    float x = clamp((d.y + ENV_HORIZON_BAND) / (2.0 * ENV_HORIZON_BAND), 0.0, 1.0);
    float blend = x * x * (3.0 - 2.0 * x);
    float glow = exp((clamp(dot(d, u_env_light_dir), -1.0, 1.0) - 1.0) / ENV_SUN_WIDTH);
    return clamp(ground + (sky - ground) * blend + glow * max(u_env_light_color, 0.0),
                 0.0, 1.0);
}
