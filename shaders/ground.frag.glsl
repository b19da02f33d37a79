#version 330 core
// Grey floor with a 0.5 m grid (1 m lines stronger), anti-aliased analytically with screen-space
// derivatives (deterministic: no MSAA needed), fading into the background with distance so the
// floor has no visible edge.
in vec3 v_world;

uniform vec3 u_ground;
uniform vec3 u_grid;
uniform int u_show_grid;
uniform vec3 u_center;       // fade centre (the scene's middle on the floor)
uniform float u_fade_radius; // metres
uniform vec3 u_background_top;
uniform vec3 u_background_bottom;
uniform float u_viewport_height;
uniform float u_pixel_ratio;  // device pixels per logical pixel: line widths scale with it

out vec4 frag_color;

float grid_line(vec2 coord, float spacing, float width_px) {
    vec2 c = coord / spacing;
    vec2 d = fwidth(c);
    vec2 g = abs(fract(c - 0.5) - 0.5) / max(d, vec2(1e-6));
    float line = min(g.x, g.y);
    // Fade lines out where they get denser than ~3 pixels apart (moire at grazing angles).
    float density = clamp(1.5 - 0.5 * max(d.x, d.y) * 6.0 * u_pixel_ratio, 0.0, 1.0);
    return (1.0 - clamp(line - 0.5 * width_px + 0.5, 0.0, 1.0)) * density;
}

void main() {
    vec3 color = u_ground;
    if (u_show_grid != 0) {
        float minor = grid_line(v_world.xz, 0.5, 1.0 * u_pixel_ratio);
        float major = grid_line(v_world.xz, 1.0, 1.4 * u_pixel_ratio);
        color = mix(color, u_grid, max(0.35 * minor, 0.7 * major));
    }
    float r = length(v_world.xz - u_center.xz) / u_fade_radius;
    float fade = smoothstep(0.55, 1.0, r);
    float t = clamp(gl_FragCoord.y / u_viewport_height, 0.0, 1.0);
    vec3 background = mix(u_background_bottom, u_background_top, t);
    frag_color = vec4(mix(color, background, fade), 1.0);
}
