#version 330 core
// Soft studio lighting for the skeleton: a sky/ground hemisphere, a warm key light from above
// front, a cool fill from the other side, a faint rim and a small specular highlight.
in vec3 v_world;
in vec3 v_normal;
in vec3 v_color;

uniform vec3 u_eye;

out vec4 frag_color;

void main() {
    vec3 n = normalize(v_normal);
    vec3 to_eye = normalize(u_eye - v_world);
    if (dot(n, to_eye) < 0.0) n = -n;  // open cylinder ends seen from inside

    const vec3 key_dir = normalize(vec3(0.45, 0.85, 0.55));
    const vec3 fill_dir = normalize(vec3(-0.6, 0.35, -0.4));
    float hemi = 0.5 + 0.5 * n.y;
    vec3 ambient = mix(vec3(0.30, 0.29, 0.28), vec3(0.46, 0.47, 0.50), hemi);
    float key = max(dot(n, key_dir), 0.0);
    float fill = max(dot(n, fill_dir), 0.0);
    // Powers by multiplication: pow() is exp2(log2()) per fragment in llvmpipe.
    float facing = 1.0 - max(dot(n, to_eye), 0.0);
    float rim = facing * facing * facing;
    vec3 h = normalize(key_dir + to_eye);
    float s1 = max(dot(n, h), 0.0);
    float s2 = s1 * s1, s4 = s2 * s2, s8 = s4 * s4, s16 = s8 * s8, s32 = s16 * s16;
    float spec = s32 * s8;  // exponent 40

    vec3 lit = v_color * (ambient + 0.62 * key * vec3(1.0, 0.98, 0.95) + 0.22 * fill * vec3(0.92, 0.95, 1.0))
             + 0.10 * rim * vec3(1.0) + 0.14 * spec * vec3(1.0);
    frag_color = vec4(lit, 1.0);
}
