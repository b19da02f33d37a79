// scene.cpp: preparing motions for display, default tints, layout and the scene queries the
// camera needs (see scene.h). No GL.
#include "renderer/scene.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "motion/display_transform.h"
#include "motion/error.h"

namespace tv {

namespace {

// Main direction of travel of the visible roots on the floor, (x, z), unit length: the principal
// axis of all root positions (robust to paths that curve or come back), signed by the overall
// first-to-last displacement. `spread`: RMS distance of the roots from their mean, metres.
glm::vec2 travel_direction(const Scene& scene, float& spread) {
    glm::vec2 mean(0.0f), displacement(0.0f);
    int n = 0;
    for (const SceneMotion& m : scene.motions) {
        if (!m.visible || m.frames() == 0) continue;
        for (int f = 0; f < m.frames(); ++f) {
            mean += glm::vec2(m.at(f, kRoot).x, m.at(f, kRoot).z);
            ++n;
        }
        displacement += glm::vec2(m.at(m.frames() - 1, kRoot).x - m.at(0, kRoot).x, m.at(m.frames() - 1, kRoot).z - m.at(0, kRoot).z);
    }
    spread = 0.0f;
    if (n == 0) return glm::vec2(0.0f, 1.0f);
    mean /= static_cast<float>(n);
    float sxx = 0, sxz = 0, szz = 0;
    for (const SceneMotion& m : scene.motions) {
        if (!m.visible) continue;
        for (int f = 0; f < m.frames(); ++f) {
            const glm::vec2 d = glm::vec2(m.at(f, kRoot).x, m.at(f, kRoot).z) - mean;
            sxx += d.x * d.x;
            sxz += d.x * d.y;
            szz += d.y * d.y;
        }
    }
    spread = std::sqrt((sxx + szz) / n);
    const float angle = 0.5f * std::atan2(2.0f * sxz, sxx - szz);  // principal axis of the covariance
    glm::vec2 axis(std::cos(angle), std::sin(angle));
    if (glm::dot(axis, displacement) < 0.0f) axis = -axis;
    return axis;
}

}  // namespace


SceneLayout parse_scene_layout(const std::string& text) {
    if (text == "overlay") return SceneLayout::kOverlay;
    if (text == "row") return SceneLayout::kRow;
    throw InputError("--layout: expected overlay or row, got '" + text + "'");
}

int SceneMotion::frame_at(double seconds) const {
    const int n = frames();
    if (n <= 0) return 0;
    // floor(x + 0.5) rather than lround: frame N given as N / fps must map back to N exactly.
    const double f = std::floor(std::max(0.0, seconds) * fps + 0.5);
    return static_cast<int>(std::min<double>(f, n - 1));
}

SceneMotion prepare_scene_motion(const Motion& motion) {
    if (motion.frames() <= 0) throw InputError("motion '" + motion.label + "': no frames to render");
    SceneMotion m;
    m.joints = motion_to_display(motion);
    m.feet = foot_states(motion);
    m.fps = motion.fps;
    m.label = motion.label;
    for (const glm::vec3& p : m.joints) m.bounds.add(p);
    float floor_y = 1e30f;
    for (int f = 0; f < m.frames(); ++f)
        for (int j : kFootJoints) floor_y = std::min(floor_y, m.at(f, j).y);
    m.floor_y = floor_y;
    return m;
}

glm::vec3 palette_color(int index) {
    // Distinct, print-friendly hues that read well on the light grey stage.
    static const glm::vec3 kPalette[] = {
        {0.12f, 0.40f, 0.85f},  // blue
        {0.90f, 0.35f, 0.05f},  // orange
        {0.15f, 0.62f, 0.25f},  // green
        {0.70f, 0.15f, 0.65f},  // purple
        {0.85f, 0.10f, 0.15f},  // red
        {0.05f, 0.60f, 0.65f},  // teal
        {0.55f, 0.40f, 0.15f},  // brown
        {0.45f, 0.45f, 0.50f},  // grey
    };
    const int n = static_cast<int>(sizeof(kPalette) / sizeof(kPalette[0]));
    return kPalette[((index % n) + n) % n];
}

void assign_default_tints(Scene& scene) {
    const bool several =
        std::count_if(scene.motions.begin(), scene.motions.end(), [](const SceneMotion& m) { return m.visible; }) > 1;
    for (size_t i = 0; i < scene.motions.size(); ++i) {
        scene.motions[i].tint = palette_color(static_cast<int>(i));
        scene.motions[i].tint_strength = several ? 0.55f : 0.0f;
    }
}

std::vector<glm::vec3> layout_offsets(const Scene& scene) {
    std::vector<glm::vec3> offsets(scene.motions.size(), glm::vec3(0.0f));
    if (scene.options.layout != SceneLayout::kRow) return offsets;
    const float gap = std::max(0.0f, scene.options.row_gap);
    // Lanes side by side: along X, unless the motions mostly travel along X, then along Z.
    float spread = 0.0f;
    const glm::vec2 travel = travel_direction(scene, spread);
    const int axis = (spread > 0.15f && std::abs(travel.x) > std::abs(travel.y)) ? 2 : 0;
    // Extents of the visible motions along that axis; slots follow each other and the row is
    // centred on 0.
    float total = 0.0f;
    int visible = 0;
    for (const SceneMotion& m : scene.motions)
        if (m.visible && !m.bounds.empty()) {
            total += m.bounds.size()[axis];
            ++visible;
        }
    if (visible == 0) return offsets;
    total += gap * (visible - 1);
    float cursor = -0.5f * total;
    for (size_t i = 0; i < scene.motions.size(); ++i) {
        const SceneMotion& m = scene.motions[i];
        if (!m.visible || m.bounds.empty()) continue;
        // Only the lane axis moves: progress along the other one stays comparable.
        offsets[i][axis] = cursor - m.bounds.min[axis];
        cursor += m.bounds.size()[axis] + gap;
    }
    return offsets;
}

Bounds scene_bounds(const Scene& scene) {
    const std::vector<glm::vec3> offsets = layout_offsets(scene);
    Bounds b;
    for (size_t i = 0; i < scene.motions.size(); ++i) {
        const SceneMotion& m = scene.motions[i];
        if (!m.visible || m.bounds.empty()) continue;
        b.add(m.bounds.min + offsets[i]);
        b.add(m.bounds.max + offsets[i]);
    }
    return b;
}

float scene_floor(const Scene& scene) {
    float floor_y = 1e30f;
    for (const SceneMotion& m : scene.motions)
        if (m.visible && m.frames() > 0) floor_y = std::min(floor_y, m.floor_y);
    return floor_y > 1e29f ? 0.0f : floor_y;
}

glm::vec3 scene_current_root(const Scene& scene) {
    const std::vector<glm::vec3> offsets = layout_offsets(scene);
    glm::vec3 sum(0.0f);
    int n = 0;
    for (size_t i = 0; i < scene.motions.size(); ++i) {
        const SceneMotion& m = scene.motions[i];
        if (!m.visible || m.frames() == 0) continue;
        sum += m.at(m.frame_at(scene.time), kRoot) + offsets[i];
        ++n;
    }
    return n > 0 ? sum / static_cast<float>(n) : glm::vec3(0.0f);
}

float scene_preferred_azimuth(const Scene& scene) {
    constexpr float kDeg = 180.0f / 3.14159265358979f;
    // Where the bodies face, on average over all frames: forward = up x (right hip - left hip)
    // in the display frame.
    glm::vec3 facing(0.0f);
    for (const SceneMotion& m : scene.motions) {
        if (!m.visible) continue;
        for (int f = 0; f < m.frames(); ++f) {
            const glm::vec3 hips = m.at(f, kRH) - m.at(f, kLH);
            const glm::vec3 forward(hips.z, 0.0f, -hips.x);
            const float len = glm::length(forward);
            if (len > 1e-6f) facing += forward / len;
        }
    }
    if (glm::length(facing) < 1e-3f) return 35.0f;
    const float facing_az = std::atan2(facing.x, facing.z) * kDeg;
    // Always a 3/4 view of the front: 35 degrees off it for motions in place, 60 degrees when the
    // bodies travel (more than 0.5 m RMS around their mean), so the path spreads over the image.
    // A sequence still of a travelling body is seen from the side, where its poses line up across
    // the image instead of behind one another.
    float spread = 0.0f;
    travel_direction(scene, spread);
    if (spread > 0.5f && scene.options.sequence >= 2) return facing_az + 90.0f;
    return facing_az + (spread > 0.5f ? 60.0f : 35.0f);
}

glm::vec3 sequence_pose_offset(const Scene& scene, int index, int k) {
    const int count = scene.options.sequence;
    if (count < 2 || index < 0 || index >= static_cast<int>(scene.motions.size())) return glm::vec3(0.0f);
    const SceneMotion& m = scene.motions[index];
    if (m.frames() == 0) return glm::vec3(0.0f);
    const std::vector<int> frames = sequence_frames(m.frames(), count);
    float spacing = scene.options.sequence_spacing;
    if (spacing < 0.0f) {
        float moved = 0.0f;
        for (size_t i = 1; i < frames.size(); ++i) {
            glm::vec3 d = m.at(frames[i], kRoot) - m.at(frames[i - 1], kRoot);
            d.y = 0.0f;
            moved += glm::length(d);
        }
        spacing = moved / std::max<size_t>(1, frames.size() - 1) < 0.3f ? 0.55f : 0.0f;
    }
    if (spacing == 0.0f) return glm::vec3(0.0f);
    // Towards the body's left (right hip -> left hip at the first frame): with the automatic 3/4
    // front view that is left to right in the image, so time reads like text.
    glm::vec3 left = m.at(0, kLH) - m.at(0, kRH);
    left.y = 0.0f;
    const float len = glm::length(left);
    left = len > 1e-6f ? left / len : glm::vec3(1, 0, 0);
    return left * (spacing * static_cast<float>(k));
}

namespace {

// The points of one drawn pose the camera must keep in view: the 21 joints and the top of the head
// ball, which reaches 0.234 m above the last joint (BUN).
void add_pose_points(std::vector<glm::vec3>& out, const SceneMotion& m, int f, const glm::vec3& offset) {
    for (int j = 0; j < kNumJoints; ++j) out.push_back(m.at(f, j) + offset);
    out.push_back(display_head_top(m.at(f, kBLN), m.at(f, kBUN)) + offset);
}

}  // namespace

CameraScene camera_scene(const Scene& scene) {
    CameraScene c;
    const std::vector<glm::vec3> offsets = layout_offsets(scene);
    for (size_t i = 0; i < scene.motions.size(); ++i) {
        const SceneMotion& m = scene.motions[i];
        if (!m.visible || m.frames() == 0) continue;
        const int f = m.frame_at(scene.time);
        add_pose_points(c.current_points, m, f, offsets[i]);
    }
    if (scene.options.sequence >= 2) {
        // A sequence still frames exactly the poses it shows.
        for (size_t i = 0; i < scene.motions.size(); ++i) {
            const SceneMotion& m = scene.motions[i];
            if (!m.visible || m.frames() == 0) continue;
            const std::vector<int> frames = sequence_frames(m.frames(), scene.options.sequence);
            for (size_t k = 0; k < frames.size(); ++k) {
                const glm::vec3 o = offsets[i] + sequence_pose_offset(scene, static_cast<int>(i), static_cast<int>(k));
                add_pose_points(c.points, m, frames[k], o);
            }
        }
        for (const glm::vec3& p : c.points) c.bounds.add(p);
        c.current_root = scene_current_root(scene);
        c.floor_y = scene_floor(scene);
        c.preferred_azimuth_deg = scene_preferred_azimuth(scene);
        return c;
    }
    size_t total = 0;
    for (const SceneMotion& m : scene.motions)
        if (m.visible) total += m.frames();
    const int step = static_cast<int>(std::max<size_t>(1, (total + 299) / 300));  // <= ~300 poses
    for (size_t i = 0; i < scene.motions.size(); ++i) {
        const SceneMotion& m = scene.motions[i];
        if (!m.visible || m.frames() == 0) continue;
        for (int f = 0; f < m.frames(); f += step) add_pose_points(c.points, m, f, offsets[i]);
        add_pose_points(c.points, m, m.frames() - 1, offsets[i]);
    }
    for (const glm::vec3& p : c.points) c.bounds.add(p);
    c.current_root = scene_current_root(scene);
    c.floor_y = scene_floor(scene);
    c.preferred_azimuth_deg = scene_preferred_azimuth(scene);
    return c;
}

double scene_duration(const Scene& scene) {
    double d = 0.0;
    for (const SceneMotion& m : scene.motions)
        if (m.visible) d = std::max(d, m.duration_seconds());
    return d;
}

std::vector<int> sequence_frames(int frames, int k) {
    std::vector<int> out;
    if (frames <= 0 || k <= 0) return out;
    if (k == 1 || frames == 1) return {frames - 1};
    for (int i = 0; i < k; ++i)
        out.push_back(static_cast<int>(std::floor(static_cast<double>(i) * (frames - 1) / (k - 1) + 0.5)));
    return out;
}

}  // namespace tv
