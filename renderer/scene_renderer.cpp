// scene_renderer.cpp: the OpenGL 3.3 core drawing of a Scene (see scene_renderer.h).
//
// Per frame everything is rebuilt on the CPU into a few instance/vertex buffers and drawn in six
// draw calls whatever the number of motions: background, ground, contact shadows, trajectories,
// bones + joints (instanced), labels. That keeps llvmpipe far above 60 fps with five skeletons.
#include "renderer/scene_renderer.h"

#include <glad/gl.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "motion/display_transform.h"
#include "renderer/shader_sources.h"

#include <stb_easy_font.h>

namespace tv {
namespace {

constexpr float kPi = 3.14159265358979f;

GLuint compile_shader(GLenum type, const std::string& name) {
    const char* source = embedded_shader(name);
    GLuint shader = glCreateShader(type);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[4096];
        glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
        glDeleteShader(shader);
        throw std::runtime_error("shader " + name + " failed to compile: " + log);
    }
    return shader;
}

GLuint link_program(const std::string& stem) {
    GLuint vs = compile_shader(GL_VERTEX_SHADER, stem + ".vert.glsl");
    GLuint fs = compile_shader(GL_FRAGMENT_SHADER, stem + ".frag.glsl");
    GLuint program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[4096];
        glGetProgramInfoLog(program, sizeof(log), nullptr, log);
        glDeleteProgram(program);
        throw std::runtime_error("shader program " + stem + " failed to link: " + log);
    }
    return program;
}

struct MeshVertex {
    glm::vec3 position;
    glm::vec3 normal;
};

// Open cylinder of radius 1 from y = 0 to y = 1 (the joint spheres cap its ends).
std::vector<MeshVertex> make_cylinder(int segments) {
    std::vector<MeshVertex> v;
    for (int i = 0; i < segments; ++i) {
        const float a0 = 2.0f * kPi * i / segments, a1 = 2.0f * kPi * (i + 1) / segments;
        const glm::vec3 n0(std::cos(a0), 0, std::sin(a0)), n1(std::cos(a1), 0, std::sin(a1));
        const MeshVertex b0{n0, n0}, b1{n1, n1}, t0{n0 + glm::vec3(0, 1, 0), n0}, t1{n1 + glm::vec3(0, 1, 0), n1};
        v.insert(v.end(), {b0, t0, b1, b1, t0, t1});
    }
    return v;
}

// UV sphere of radius 1.
std::vector<MeshVertex> make_sphere(int slices, int stacks) {
    auto point = [&](int i, int k) {
        const float theta = kPi * k / stacks, phi = 2.0f * kPi * i / slices;
        const glm::vec3 p(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
        return MeshVertex{p, p};
    };
    std::vector<MeshVertex> v;
    for (int k = 0; k < stacks; ++k)
        for (int i = 0; i < slices; ++i) {
            const MeshVertex a = point(i, k), b = point(i + 1, k), c = point(i, k + 1), d = point(i + 1, k + 1);
            if (k > 0) v.insert(v.end(), {a, b, c});
            if (k < stacks - 1) v.insert(v.end(), {b, d, c});
        }
    return v;
}

struct Instance {
    float model[16];
    glm::vec3 color;
};

struct FlatVertex {
    glm::vec3 position;
    glm::vec4 color;
};

Instance make_instance(const glm::mat4& m, const glm::vec3& color) {
    Instance in;
    std::copy(glm::value_ptr(m), glm::value_ptr(m) + 16, in.model);
    in.color = color;
    return in;
}

// Model matrix of the unit cylinder stretched from a to b with the given radius.
glm::mat4 bone_matrix(const glm::vec3& a, const glm::vec3& b, float radius) {
    glm::vec3 axis = b - a;
    const float length = glm::length(axis);
    const glm::vec3 y = length > 1e-6f ? axis / length : glm::vec3(0, 1, 0);
    const glm::vec3 ref = std::abs(y.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 x = glm::normalize(glm::cross(y, ref));
    const glm::vec3 z = glm::cross(x, y);
    glm::mat4 m(1.0f);
    m[0] = glm::vec4(x * radius, 0);
    m[1] = glm::vec4(y * length, 0);
    m[2] = glm::vec4(z * radius, 0);
    m[3] = glm::vec4(a, 1);
    return m;
}

glm::mat4 sphere_matrix(const glm::vec3& c, float radius) {
    glm::mat4 m(radius);
    m[3] = glm::vec4(c, 1);
    return m;
}

glm::vec3 lighten(const glm::vec3& c, float amount) { return glm::mix(c, glm::vec3(1.0f), amount); }

// A ribbon of `width` metres along the points (on the floor plane), as triangles.
void append_ribbon(std::vector<FlatVertex>& out, const std::vector<glm::vec3>& points, float width,
                   const glm::vec4& color) {
    if (points.size() < 2) return;
    const size_t n = points.size();
    std::vector<glm::vec3> left(n), right(n);
    for (size_t i = 0; i < n; ++i) {
        const glm::vec3 prev = points[i > 0 ? i - 1 : i], next = points[i + 1 < n ? i + 1 : i];
        glm::vec3 t = next - prev;
        t.y = 0;
        const float len = glm::length(t);
        t = len > 1e-6f ? t / len : glm::vec3(1, 0, 0);
        const glm::vec3 side(-t.z, 0, t.x);
        left[i] = points[i] + side * (0.5f * width);
        right[i] = points[i] - side * (0.5f * width);
    }
    for (size_t i = 0; i + 1 < n; ++i) {
        // Skip standing-still segments: they would make degenerate slivers.
        if (glm::length(points[i + 1] - points[i]) < 1e-5f) continue;
        out.push_back({left[i], color});
        out.push_back({right[i], color});
        out.push_back({left[i + 1], color});
        out.push_back({left[i + 1], color});
        out.push_back({right[i], color});
        out.push_back({right[i + 1], color});
    }
}

// A filled disc on the floor (the current root position on the trajectory).
void append_disc(std::vector<FlatVertex>& out, const glm::vec3& c, float radius, const glm::vec4& color) {
    const int segments = 24;
    for (int i = 0; i < segments; ++i) {
        const float a0 = 2.0f * kPi * i / segments, a1 = 2.0f * kPi * (i + 1) / segments;
        out.push_back({c, color});
        out.push_back({c + radius * glm::vec3(std::cos(a0), 0, std::sin(a0)), color});
        out.push_back({c + radius * glm::vec3(std::cos(a1), 0, std::sin(a1)), color});
    }
}

// Appends `text` as pixel-space triangles (stb_easy_font quads), top-left at (x, y), scaled.
void append_text(std::vector<FlatVertex>& out, const std::string& text, float x, float y, float scale,
                 const glm::vec4& color) {
    static char buffer[64 * 1024];
    std::string copy = text;
    const int quads = stb_easy_font_print(0, 0, &copy[0], nullptr, buffer, sizeof(buffer));
    const float* v = reinterpret_cast<const float*>(buffer);
    for (int q = 0; q < quads; ++q) {
        glm::vec3 p[4];
        for (int k = 0; k < 4; ++k) {
            const float* vk = v + (q * 4 + k) * 4;  // x, y, z, packed colour
            p[k] = glm::vec3(x + vk[0] * scale, y + vk[1] * scale, 0.0f);
        }
        out.insert(out.end(), {{p[0], color}, {p[1], color}, {p[2], color}, {p[0], color}, {p[2], color}, {p[3], color}});
    }
}

}  // namespace

struct SceneRenderer::Impl {
    GLuint mesh_program = 0, ground_program = 0, background_program = 0, shadow_program = 0, flat_program = 0;
    GLuint cylinder_vbo = 0, sphere_vbo = 0, quad_vbo = 0;
    GLuint bone_vao = 0, joint_vao = 0, bone_instances = 0, joint_instances = 0;
    GLuint ground_vao = 0, ground_vbo = 0;
    GLuint shadow_vao = 0, shadow_instances = 0;
    GLuint flat_vao = 0, flat_vbo = 0;
    GLuint empty_vao = 0;
    GLsizei cylinder_count = 0, sphere_count = 0;
    float pixel_ratio = 1.0f;

    // Per-frame CPU buffers, kept to avoid reallocations.
    std::vector<Instance> bones, joints;
    std::vector<glm::vec4> discs;
    std::vector<FlatVertex> floor_lines, labels;

    void setup_mesh_vao(GLuint vao, GLuint mesh_vbo, GLuint instance_vbo) {
        glBindVertexArray(vao);
        glBindBuffer(GL_ARRAY_BUFFER, mesh_vbo);
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex), reinterpret_cast<void*>(0));
        glEnableVertexAttribArray(1);
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex), reinterpret_cast<void*>(sizeof(glm::vec3)));
        glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
        for (int c = 0; c < 4; ++c) {
            glEnableVertexAttribArray(2 + c);
            glVertexAttribPointer(2 + c, 4, GL_FLOAT, GL_FALSE, sizeof(Instance),
                                  reinterpret_cast<void*>(sizeof(float) * 4 * c));
            glVertexAttribDivisor(2 + c, 1);
        }
        glEnableVertexAttribArray(6);
        glVertexAttribPointer(6, 3, GL_FLOAT, GL_FALSE, sizeof(Instance), reinterpret_cast<void*>(offsetof(Instance, color)));
        glVertexAttribDivisor(6, 1);
    }

    static GLuint upload(const std::vector<MeshVertex>& v) {
        GLuint vbo = 0;
        glGenBuffers(1, &vbo);
        glBindBuffer(GL_ARRAY_BUFFER, vbo);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(MeshVertex)), v.data(), GL_STATIC_DRAW);
        return vbo;
    }

    Impl() {
        mesh_program = link_program("mesh");
        ground_program = link_program("ground");
        background_program = link_program("background");
        shadow_program = link_program("shadow");
        flat_program = link_program("flat");

        const std::vector<MeshVertex> cylinder = make_cylinder(14), sphere = make_sphere(16, 10);
        cylinder_count = static_cast<GLsizei>(cylinder.size());
        sphere_count = static_cast<GLsizei>(sphere.size());
        cylinder_vbo = upload(cylinder);
        sphere_vbo = upload(sphere);
        glGenBuffers(1, &bone_instances);
        glGenBuffers(1, &joint_instances);
        glGenVertexArrays(1, &bone_vao);
        glGenVertexArrays(1, &joint_vao);
        setup_mesh_vao(bone_vao, cylinder_vbo, bone_instances);
        setup_mesh_vao(joint_vao, sphere_vbo, joint_instances);

        glGenVertexArrays(1, &ground_vao);
        glGenBuffers(1, &ground_vbo);
        glBindVertexArray(ground_vao);
        glBindBuffer(GL_ARRAY_BUFFER, ground_vbo);
        glBufferData(GL_ARRAY_BUFFER, sizeof(glm::vec3) * 6, nullptr, GL_DYNAMIC_DRAW);
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), reinterpret_cast<void*>(0));

        const float quad[] = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
        glGenBuffers(1, &quad_vbo);
        glBindBuffer(GL_ARRAY_BUFFER, quad_vbo);
        glBufferData(GL_ARRAY_BUFFER, sizeof(quad), quad, GL_STATIC_DRAW);
        glGenVertexArrays(1, &shadow_vao);
        glGenBuffers(1, &shadow_instances);
        glBindVertexArray(shadow_vao);
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(float) * 2, reinterpret_cast<void*>(0));
        glBindBuffer(GL_ARRAY_BUFFER, shadow_instances);
        glEnableVertexAttribArray(1);
        glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(glm::vec4), reinterpret_cast<void*>(0));
        glVertexAttribDivisor(1, 1);

        glGenVertexArrays(1, &flat_vao);
        glGenBuffers(1, &flat_vbo);
        glBindVertexArray(flat_vao);
        glBindBuffer(GL_ARRAY_BUFFER, flat_vbo);
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(FlatVertex), reinterpret_cast<void*>(0));
        glEnableVertexAttribArray(1);
        glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(FlatVertex), reinterpret_cast<void*>(sizeof(glm::vec3)));

        glGenVertexArrays(1, &empty_vao);
        glBindVertexArray(0);
        glBindBuffer(GL_ARRAY_BUFFER, 0);
    }

    ~Impl() {
        GLuint programs[] = {mesh_program, ground_program, background_program, shadow_program, flat_program};
        for (GLuint p : programs) glDeleteProgram(p);
        GLuint buffers[] = {cylinder_vbo, sphere_vbo, quad_vbo, bone_instances, joint_instances, ground_vbo, shadow_instances, flat_vbo};
        glDeleteBuffers(sizeof(buffers) / sizeof(buffers[0]), buffers);
        GLuint vaos[] = {bone_vao, joint_vao, ground_vao, shadow_vao, flat_vao, empty_vao};
        glDeleteVertexArrays(sizeof(vaos) / sizeof(vaos[0]), vaos);
    }

    // Appends one pose (bones, joints, shadows) of motion m at frame f.
    void add_pose(const Scene& scene, const SceneMotion& m, int f, const glm::vec3& offset, float fade) {
        const SceneStyle& style = scene.options.style;
        const float floor_y = scene_floor(scene);
        auto chain_color = [&](int joint) {
            glm::vec3 c = style.chain_colors[joint_chain(joint)];
            c = glm::mix(c, m.tint, std::clamp(m.tint_strength, 0.0f, 1.0f));
            // Sequence stills: earlier poses fade towards a light tone.
            return glm::mix(glm::vec3(0.93f, 0.93f, 0.94f), c, fade);
        };
        for (int j = 1; j < kNumJoints; ++j) {
            const glm::vec3 a = m.at(f, joint_parent(j)) + offset, b = m.at(f, j) + offset;
            bones.push_back(make_instance(bone_matrix(a, b, style.bone_radius), chain_color(j)));
        }
        for (int j = 0; j < kNumJoints; ++j) {
            const bool head = j == kBUN;  // the head ball sits on the upper neck, as in the exports
            const glm::vec3 p = (head ? display_head_centre(m.at(f, kBLN), m.at(f, kBUN)) : m.at(f, j)) + offset;
            glm::vec3 color = lighten(chain_color(j), 0.18f);
            float radius = head ? kDisplayHeadRadius : style.joint_radius;
            if (scene.options.foot_contact && !m.feet.empty()) {
                for (int k = 0; k < 4; ++k)
                    if (kFootJoints[k] == j) {
                        const FootState s = m.feet[f][k];
                        if (s == FootState::kPlanted) color = glm::mix(glm::vec3(0.93f), style.contact_planted, fade);
                        if (s == FootState::kSliding) color = glm::mix(glm::vec3(0.93f), style.contact_sliding, fade);
                        if (s != FootState::kAir) radius *= 1.25f;
                    }
            }
            joints.push_back(make_instance(sphere_matrix(p, radius), color));
            // Contact shadow: darker and tighter near the floor, gone above ~1.2 m.
            const float height = std::max(0.0f, p.y - floor_y);
            const float strength = 0.40f * fade * std::max(0.0f, 1.0f - height / 1.2f);
            if (strength > 0.0f) discs.emplace_back(p.x, p.z, 0.10f + 0.12f * height, strength);
        }
    }

    Camera render(const Scene& scene, const Camera& camera_in, int width, int height) {
        const float aspect = static_cast<float>(width) / static_cast<float>(std::max(1, height));
        const Camera camera = resolved_camera(scene, camera_in, width, height);
        const glm::mat4 view_projection = camera_projection_matrix(camera, aspect) * camera_view_matrix(camera);
        const glm::vec3 eye = camera_eye(camera);
        const SceneStyle& style = scene.options.style;
        const float floor_y = scene_floor(scene);
        const std::vector<glm::vec3> offsets = layout_offsets(scene);
        const Bounds bounds = scene_bounds(scene);

        bones.clear();
        joints.clear();
        discs.clear();
        floor_lines.clear();
        labels.clear();
        const bool sequence = scene.options.sequence >= 2;
        for (size_t i = 0; i < scene.motions.size(); ++i) {
            const SceneMotion& m = scene.motions[i];
            if (!m.visible || m.frames() == 0) continue;
            if (sequence) {
                const std::vector<int> frames = sequence_frames(m.frames(), scene.options.sequence);
                for (size_t k = 0; k < frames.size(); ++k) {
                    const float t = frames.size() > 1 ? static_cast<float>(k) / (frames.size() - 1) : 1.0f;
                    const glm::vec3 o = offsets[i] + sequence_pose_offset(scene, static_cast<int>(i), static_cast<int>(k));
                    add_pose(scene, m, frames[k], o, 0.22f + 0.78f * t);
                }
            } else {
                add_pose(scene, m, m.frame_at(scene.time), offsets[i], 1.0f);
            }
        }

        // Trajectories: the whole root path faint, the part up to now solid, and a dot at now.
        if (scene.options.trajectory) {
            for (size_t i = 0; i < scene.motions.size(); ++i) {
                const SceneMotion& m = scene.motions[i];
                if (!m.visible || m.frames() == 0) continue;
                const int now = sequence ? m.frames() - 1 : m.frame_at(scene.time);
                glm::vec3 base = m.tint_strength > 0.0f ? m.tint * 0.8f : glm::vec3(0.22f, 0.24f, 0.30f);
                std::vector<glm::vec3> path;
                path.reserve(m.frames());
                for (int f = 0; f < m.frames(); ++f) {
                    glm::vec3 p = m.at(f, kRoot) + offsets[i];
                    p.y = floor_y;
                    path.push_back(p);
                }
                // At least ~2.5 pixels wide however far the camera is (a wide scene's paths would
                // otherwise vanish).
                const float pixel = 2.0f * camera.distance * std::tan(camera.fov_y_deg * kPi / 360.0f) / height * pixel_ratio;
                const float w = std::max(style.trajectory_width, 2.5f * pixel);
                append_ribbon(floor_lines, path, w, glm::vec4(base, 0.35f));
                std::vector<glm::vec3> done(path.begin(), path.begin() + now + 1);
                append_ribbon(floor_lines, done, w, glm::vec4(base, 0.9f));
                append_disc(floor_lines, path[now], w * 1.6f, glm::vec4(base, 0.95f));
            }
        }

        // Labels above the heads (at the last shown pose), in pixels; a label that would overlap
        // one already placed moves up a line (down, when it is already at the top of the image).
        if (scene.options.labels) {
            const float scale = std::max(1.0f, std::floor(height / 270.0f + 0.5f));
            std::vector<glm::vec4> placed;  // x0, y0, x1, y1
            for (size_t i = 0; i < scene.motions.size(); ++i) {
                const SceneMotion& m = scene.motions[i];
                if (!m.visible || m.frames() == 0 || m.label.empty()) continue;
                const int f = sequence ? m.frames() - 1 : m.frame_at(scene.time);
                const glm::vec3 shift = sequence ? sequence_pose_offset(scene, static_cast<int>(i), scene.options.sequence - 1) : glm::vec3(0.0f);
                const glm::vec4 clip = view_projection * glm::vec4(m.at(f, kBUN) + offsets[i] + shift + glm::vec3(0, 0.22f, 0), 1.0f);
                if (clip.w <= 0.0f) continue;
                const float sx = (clip.x / clip.w * 0.5f + 0.5f) * width;
                const float sy = (1.0f - (clip.y / clip.w * 0.5f + 0.5f)) * height;
                std::string text = m.label;
                if (text.size() > 60) text = text.substr(0, 57) + "...";
                const float w = stb_easy_font_width(&text[0]) * scale;
                const float line = 11.0f * scale;
                const glm::vec3 color = m.tint_strength > 0.0f ? m.tint * 0.75f : style.label;
                // Kept inside the image.
                const float x = std::clamp(sx - 0.5f * w, 4.0f * scale, std::max(4.0f * scale, width - w - 4.0f * scale));
                float y = std::clamp(sy - 8.0f * scale, 4.0f * scale, height - 12.0f * scale);
                float step = -line;  // up a line; down instead once the top edge is reached
                for (int attempt = 0; attempt < 8; ++attempt) {
                    bool overlaps = false;
                    for (const glm::vec4& r : placed)
                        overlaps = overlaps || (x < r.z && x + w > r.x && y < r.w && y + line > r.y);
                    if (!overlaps) break;
                    if (y + step < 0.0f) step = line;
                    y += step;
                }
                placed.emplace_back(x - 2.0f * scale, y, x + w + 2.0f * scale, y + line);
                append_text(labels, text, std::floor(x), std::floor(y), scale, glm::vec4(color, 1.0f));
            }
        }
        if (!scene.options.caption.empty()) {
            const float scale = std::max(1.0f, std::floor(height / 270.0f + 0.5f));
            append_text(labels, scene.options.caption, 5.0f * scale, 4.0f * scale, scale, glm::vec4(style.label, 1.0f));
        }

        glViewport(0, 0, width, height);
        glDisable(GL_BLEND);
        glDisable(GL_CULL_FACE);
        glDisable(GL_DITHER);
        glDepthMask(GL_TRUE);
        glClearColor(style.background_top.r, style.background_top.g, style.background_top.b, 1.0f);
        glClearDepth(1.0);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

        // Ground: a square around the scene, large enough to fade out before its edge.
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LEQUAL);
        const glm::vec3 center = bounds.empty() ? glm::vec3(0.0f) : bounds.center();
        const glm::vec3 extent = bounds.size();
        const float fade_radius = std::max({6.0f, 1.5f * std::max(extent.x, extent.z), 2.5f * camera.distance});
        const float half = fade_radius * 1.05f;
        const glm::vec3 ground[6] = {
            {center.x - half, floor_y, center.z - half}, {center.x + half, floor_y, center.z - half},
            {center.x + half, floor_y, center.z + half}, {center.x - half, floor_y, center.z - half},
            {center.x + half, floor_y, center.z + half}, {center.x - half, floor_y, center.z + half}};
        glUseProgram(ground_program);
        glUniformMatrix4fv(glGetUniformLocation(ground_program, "u_view_projection"), 1, GL_FALSE, glm::value_ptr(view_projection));
        glUniform3fv(glGetUniformLocation(ground_program, "u_ground"), 1, glm::value_ptr(style.ground));
        glUniform3fv(glGetUniformLocation(ground_program, "u_grid"), 1, glm::value_ptr(style.grid));
        glUniform1i(glGetUniformLocation(ground_program, "u_show_grid"), scene.options.grid ? 1 : 0);
        glUniform1f(glGetUniformLocation(ground_program, "u_pixel_ratio"), pixel_ratio);
        glUniform3fv(glGetUniformLocation(ground_program, "u_center"), 1, glm::value_ptr(center));
        glUniform1f(glGetUniformLocation(ground_program, "u_fade_radius"), fade_radius);
        glUniform3fv(glGetUniformLocation(ground_program, "u_background_top"), 1, glm::value_ptr(style.background_top));
        glUniform3fv(glGetUniformLocation(ground_program, "u_background_bottom"), 1, glm::value_ptr(style.background_bottom));
        glUniform1f(glGetUniformLocation(ground_program, "u_viewport_height"), static_cast<float>(height));
        glBindVertexArray(ground_vao);
        glBindBuffer(GL_ARRAY_BUFFER, ground_vbo);
        glBufferSubData(GL_ARRAY_BUFFER, 0, sizeof(ground), ground);
        // Only visible from above: the floor must not hide a body seen from below it.
        const bool from_above = eye.y > floor_y;
        if (from_above) glDrawArrays(GL_TRIANGLES, 0, 6);

        // Background gradient, after the ground and behind it (at the far plane, depth test on,
        // no depth writes): llvmpipe's early depth test then shades only the sky pixels.
        glDepthMask(GL_FALSE);
        glUseProgram(background_program);
        glUniform3fv(glGetUniformLocation(background_program, "u_background_top"), 1, glm::value_ptr(style.background_top));
        glUniform3fv(glGetUniformLocation(background_program, "u_background_bottom"), 1, glm::value_ptr(style.background_bottom));
        glUniform1f(glGetUniformLocation(background_program, "u_viewport_height"), static_cast<float>(height));
        glBindVertexArray(empty_vao);
        glDrawArrays(GL_TRIANGLES, 0, 3);

        // Decals on the floor: shadows, then trajectories; blended, no depth writes, pulled
        // towards the camera so they win against the floor they lie on.
        glEnable(GL_BLEND);
        glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
        glDepthMask(GL_FALSE);
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(-1.0f, -4.0f);
        if (from_above && !discs.empty()) {
            glUseProgram(shadow_program);
            glUniformMatrix4fv(glGetUniformLocation(shadow_program, "u_view_projection"), 1, GL_FALSE, glm::value_ptr(view_projection));
            glUniform1f(glGetUniformLocation(shadow_program, "u_floor_y"), floor_y);
            glBindVertexArray(shadow_vao);
            glBindBuffer(GL_ARRAY_BUFFER, shadow_instances);
            glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(discs.size() * sizeof(glm::vec4)), discs.data(), GL_STREAM_DRAW);
            glDrawArraysInstanced(GL_TRIANGLES, 0, 6, static_cast<GLsizei>(discs.size()));
        }
        if (!floor_lines.empty()) {
            glPolygonOffset(-2.0f, -8.0f);
            glUseProgram(flat_program);
            glUniformMatrix4fv(glGetUniformLocation(flat_program, "u_matrix"), 1, GL_FALSE, glm::value_ptr(view_projection));
            glBindVertexArray(flat_vao);
            glBindBuffer(GL_ARRAY_BUFFER, flat_vbo);
            glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(floor_lines.size() * sizeof(FlatVertex)), floor_lines.data(), GL_STREAM_DRAW);
            glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(floor_lines.size()));
        }
        glDisable(GL_POLYGON_OFFSET_FILL);
        glDisable(GL_BLEND);
        glDepthMask(GL_TRUE);

        // The skeletons.
        glUseProgram(mesh_program);
        glUniformMatrix4fv(glGetUniformLocation(mesh_program, "u_view_projection"), 1, GL_FALSE, glm::value_ptr(view_projection));
        glUniform3fv(glGetUniformLocation(mesh_program, "u_eye"), 1, glm::value_ptr(eye));
        if (!bones.empty()) {
            glBindVertexArray(bone_vao);
            glBindBuffer(GL_ARRAY_BUFFER, bone_instances);
            glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bones.size() * sizeof(Instance)), bones.data(), GL_STREAM_DRAW);
            glDrawArraysInstanced(GL_TRIANGLES, 0, cylinder_count, static_cast<GLsizei>(bones.size()));
        }
        if (!joints.empty()) {
            glBindVertexArray(joint_vao);
            glBindBuffer(GL_ARRAY_BUFFER, joint_instances);
            glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(joints.size() * sizeof(Instance)), joints.data(), GL_STREAM_DRAW);
            glDrawArraysInstanced(GL_TRIANGLES, 0, sphere_count, static_cast<GLsizei>(joints.size()));
        }

        // Labels on top, in pixel coordinates (stb_easy_font's y goes down).
        glDisable(GL_DEPTH_TEST);
        if (!labels.empty()) {
            const glm::mat4 pixels = glm::ortho(0.0f, static_cast<float>(width), static_cast<float>(height), 0.0f, -1.0f, 1.0f);
            glUseProgram(flat_program);
            glUniformMatrix4fv(glGetUniformLocation(flat_program, "u_matrix"), 1, GL_FALSE, glm::value_ptr(pixels));
            glBindVertexArray(flat_vao);
            glBindBuffer(GL_ARRAY_BUFFER, flat_vbo);
            glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(labels.size() * sizeof(FlatVertex)), labels.data(), GL_STREAM_DRAW);
            glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(labels.size()));
        }

        glBindVertexArray(0);
        glBindBuffer(GL_ARRAY_BUFFER, 0);
        glUseProgram(0);
        return camera;
    }
};

SceneRenderer::SceneRenderer() : impl_(std::make_unique<Impl>()) {}
SceneRenderer::~SceneRenderer() = default;

Camera SceneRenderer::render(const Scene& scene, const Camera& camera, int width, int height) {
    return impl_->render(scene, camera, width, height);
}

void SceneRenderer::set_pixel_ratio(float ratio) { impl_->pixel_ratio = std::max(0.25f, ratio); }

Camera SceneRenderer::resolved_camera(const Scene& scene, const Camera& camera, int width, int height) {
    const float aspect = static_cast<float>(width) / static_cast<float>(std::max(1, height));
    return resolve_camera(camera, camera_scene(scene), aspect);
}

}  // namespace tv
