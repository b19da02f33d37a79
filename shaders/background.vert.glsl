#version 330 core
// A full-screen triangle for the background gradient (no vertex buffer: gl_VertexID), on the far
// plane (z = w) so it only fills what the ground left empty.
void main() {
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(p * 2.0 - 1.0, 1.0, 1.0);
}
