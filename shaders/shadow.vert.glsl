#version 330 core
// Soft contact shadows: one camera-independent disc on the floor under each joint, blended over
// the ground (instanced quads; the disc falls off in shadow.frag.glsl).
layout(location = 0) in vec2 a_corner;      // -1..1
layout(location = 1) in vec4 i_disc;        // x, z, radius, strength
uniform mat4 u_view_projection;
uniform float u_floor_y;
out vec2 v_local;
out float v_strength;
void main() {
    v_local = a_corner;
    v_strength = i_disc.w;
    vec3 world = vec3(i_disc.x + a_corner.x * i_disc.z, u_floor_y, i_disc.y + a_corner.y * i_disc.z);
    gl_Position = u_view_projection * vec4(world, 1.0);
}
