#version 330 core
// Unlit coloured triangles: trajectory ribbons on the floor (world space) and labels (pixels).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;
uniform mat4 u_matrix;
out vec4 v_color;
void main() {
    v_color = a_color;
    gl_Position = u_matrix * vec4(a_position, 1.0);
}
