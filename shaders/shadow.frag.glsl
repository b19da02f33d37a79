#version 330 core
in vec2 v_local;
in float v_strength;
out vec4 frag_color;
void main() {
    float r2 = dot(v_local, v_local);
    float a = v_strength * exp(-3.5 * r2) * (1.0 - smoothstep(0.8, 1.0, r2));
    frag_color = vec4(0.12, 0.12, 0.16, a);
}
