#version 330 core
// Light vertical gradient behind the stage.
uniform vec3 u_background_top;
uniform vec3 u_background_bottom;
uniform float u_viewport_height;
out vec4 frag_color;
void main() {
    float t = clamp(gl_FragCoord.y / u_viewport_height, 0.0, 1.0);
    frag_color = vec4(mix(u_background_bottom, u_background_top, t), 1.0);
}
