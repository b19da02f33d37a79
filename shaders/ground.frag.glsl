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

// Coverage of grid lines `width_px` wide, given cell coordinates c and their screen derivatives d
// (computed once per fragment and shared by both line spacings: llvmpipe pays per instruction).
float grid_line(vec2 c, vec2 d, float width_px) {
    vec2 g = abs(fract(c - 0.5) - 0.5) / d;
    float line = min(g.x, g.y);
    return clamp(0.5 * width_px + 0.5 - line, 0.0, 1.0);
}

void main() {
    vec3 color = u_ground;
    float r = length(v_world.xz - u_center.xz) / u_fade_radius;
    float fade = smoothstep(0.55, 1.0, r);
    vec2 c = v_world.xz * 2.0;  // 0.5 m cells
    vec2 d = max(fwidth(c), vec2(1e-6));  // outside the branch: derivatives need whole quads
    // The grid only where it can be seen (not in the faded-out distance).
    if (u_show_grid != 0 && fade < 0.999) {
        // Fade lines out where they get denser than ~3 pixels apart (moire at grazing angles);
        // the 1 m lines last twice as far as the 0.5 m ones.
        float density = clamp(1.5 - 3.0 * max(d.x, d.y) * u_pixel_ratio, 0.0, 1.0);
        float density_major = clamp(1.5 - 1.5 * max(d.x, d.y) * u_pixel_ratio, 0.0, 1.0);
        float minor = grid_line(c, d, 1.0 * u_pixel_ratio) * density;
        float major = grid_line(c * 0.5, d * 0.5, 1.4 * u_pixel_ratio) * density_major;
        color = mix(color, u_grid, max(0.35 * minor, 0.7 * major));
    }
    float t = clamp(gl_FragCoord.y / u_viewport_height, 0.0, 1.0);
    vec3 background = mix(u_background_bottom, u_background_top, t);
    frag_color = vec4(mix(color, background, fade), 1.0);
}
