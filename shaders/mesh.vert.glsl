#version 330 core
// Instanced bones (unit cylinder along +Y) and joints (unit sphere): one model matrix and one
// colour per instance, lit in world space by mesh.frag.glsl.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 i_model0;
layout(location = 3) in vec4 i_model1;
layout(location = 4) in vec4 i_model2;
layout(location = 5) in vec4 i_model3;
layout(location = 6) in vec3 i_color;

uniform mat4 u_view_projection;

out vec3 v_world;
out vec3 v_normal;
out vec3 v_color;

void main() {
    mat4 model = mat4(i_model0, i_model1, i_model2, i_model3);
    vec4 world = model * vec4(a_position, 1.0);
    v_world = world.xyz;
    // Bones scale x and z by the same radius, so the linear part keeps normals' directions.
    v_normal = mat3(model) * a_normal;
    v_color = i_color;
    gl_Position = u_view_projection * world;
}
