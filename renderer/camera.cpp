// camera.cpp: camera maths (see camera.h). No GL.
#include "renderer/camera.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "motion/error.h"

namespace tv {
namespace {

constexpr float kPi = 3.14159265358979f;
float radians(float deg) { return deg * kPi / 180.0f; }

// Unit vector from the target towards the eye.
glm::vec3 eye_direction(const Camera& c) {
    const float az = radians(c.azimuth_deg), el = radians(c.elevation_deg);
    return glm::vec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
}

// Camera basis: right, up, back (towards the eye).
void camera_basis(const Camera& c, glm::vec3& right, glm::vec3& up, glm::vec3& back) {
    back = eye_direction(c);
    right = glm::normalize(glm::cross(glm::vec3(0, 1, 0), back));
    up = glm::cross(back, right);
}

float parse_float(const std::string& text, const std::string& spec) {
    const char* begin = text.c_str();
    char* end = nullptr;
    const float v = std::strtof(begin, &end);
    if (text.empty() || end != begin + text.size() || !std::isfinite(v))
        throw InputError("--camera: expected orbit:AZ,EL,DIST with numbers, got '" + spec + "'");
    return v;
}

}  // namespace

void Bounds::add(const glm::vec3& p) {
    min = glm::min(min, p);
    max = glm::max(max, p);
}

void Bounds::add(const Bounds& b) {
    if (b.empty()) return;
    add(b.min);
    add(b.max);
}

Camera parse_camera_spec(const std::string& spec) {
    Camera c;
    if (spec == "auto") c.mode = CameraMode::kAuto;
    else if (spec == "follow") c.mode = CameraMode::kFollow;
    else if (spec == "front") c.mode = CameraMode::kFront;
    else if (spec == "side") c.mode = CameraMode::kSide;
    else if (spec == "top") c.mode = CameraMode::kTop;
    else if (spec.rfind("orbit:", 0) == 0) {
        std::vector<std::string> parts;
        std::stringstream ss(spec.substr(6));
        std::string part;
        while (std::getline(ss, part, ',')) parts.push_back(part);
        if (parts.size() != 3)
            throw InputError("--camera: expected orbit:AZ,EL,DIST (degrees, degrees, metres), got '" + spec + "'");
        c.mode = CameraMode::kOrbit;
        c.azimuth_deg = parse_float(parts[0], spec);
        c.elevation_deg = parse_float(parts[1], spec);
        c.distance = parse_float(parts[2], spec);
        if (c.elevation_deg < -89.0f || c.elevation_deg > 89.0f)
            throw InputError("--camera: orbit elevation must be within -89..89 degrees, got '" + spec + "'");
        if (c.distance < 0.1f || c.distance > 1000.0f)
            throw InputError("--camera: orbit distance must be within 0.1..1000 metres, got '" + spec + "'");
        c.auto_target = true;
    } else {
        throw InputError("--camera: unknown camera '" + spec + "' (expected auto, follow, front, side, top or orbit:AZ,EL,DIST)");
    }
    return c;
}

const char* camera_mode_name(CameraMode mode) {
    switch (mode) {
        case CameraMode::kAuto: return "auto";
        case CameraMode::kFollow: return "follow";
        case CameraMode::kOrbit: return "orbit";
        case CameraMode::kFront: return "front";
        case CameraMode::kSide: return "side";
        case CameraMode::kTop: return "top";
    }
    return "?";
}

glm::vec3 camera_eye(const Camera& camera) { return camera.target + camera.distance * eye_direction(camera); }

glm::mat4 camera_view_matrix(const Camera& camera) {
    return glm::lookAt(camera_eye(camera), camera.target, glm::vec3(0, 1, 0));
}

glm::mat4 camera_projection_matrix(const Camera& camera, float aspect) {
    const float near_plane = std::max(0.01f, camera.distance * 0.02f);
    const float far_plane = camera.distance * 20.0f + 60.0f;
    return glm::perspective(radians(camera.fov_y_deg), aspect, near_plane, far_plane);
}

void frame_points(Camera& camera, const std::vector<glm::vec3>& points, float aspect) {
    if (points.empty()) return;
    glm::vec3 right, up, back;
    camera_basis(camera, right, up, back);
    const float margin = std::clamp(camera.frame_margin, 0.0f, 0.4f);
    const float ty = std::tan(radians(camera.fov_y_deg) * 0.5f) * (1.0f - 2.0f * margin);
    const float tx = ty * aspect;
    Bounds box;
    for (const glm::vec3& p : points) box.add(p);
    glm::vec3 target = box.center();
    float distance = 0.05f;
    constexpr int kRounds = 12;
    // Distance so every point fits, then re-centre the projected extent and fit again: converges
    // in a few rounds because the correction shrinks with the asymmetry of the perspective.
    for (int round = 0; round < kRounds; ++round) {
        distance = 0.05f;
        for (const glm::vec3& p : points) {
            const glm::vec3 d = p - target;
            const float x = glm::dot(d, right), y = glm::dot(d, up), z = glm::dot(d, back);
            distance = std::max(distance, z + std::abs(x) / tx);
            distance = std::max(distance, z + std::abs(y) / ty);
        }
        if (round == kRounds - 1) break;
        float xmin = 1e30f, xmax = -1e30f, ymin = 1e30f, ymax = -1e30f;
        for (const glm::vec3& p : points) {
            const glm::vec3 d = p - target;
            const float depth = distance - glm::dot(d, back);
            const float sx = glm::dot(d, right) / depth, sy = glm::dot(d, up) / depth;
            xmin = std::min(xmin, sx); xmax = std::max(xmax, sx);
            ymin = std::min(ymin, sy); ymax = std::max(ymax, sy);
        }
        // Shift the target in the image plane by the offset of the projected centre, at the depth
        // of the target.
        target += right * (0.5f * (xmin + xmax) * distance) + up * (0.5f * (ymin + ymax) * distance);
    }
    camera.target = target;
    camera.distance = distance;
}

void frame_bounds(Camera& camera, const Bounds& bounds, float aspect) {
    if (bounds.empty()) return;
    std::vector<glm::vec3> corners;
    for (int i = 0; i < 8; ++i)
        corners.emplace_back(i & 1 ? bounds.max.x : bounds.min.x, i & 2 ? bounds.max.y : bounds.min.y,
                             i & 4 ? bounds.max.z : bounds.min.z);
    frame_points(camera, corners, aspect);
}

Camera resolve_camera(const Camera& camera, const CameraScene& scene, float aspect) {
    Camera c = camera;
    switch (c.mode) {
        case CameraMode::kFront: c.azimuth_deg = 0.0f; c.elevation_deg = 10.0f; frame_points(c, scene.points, aspect); break;
        case CameraMode::kSide: c.azimuth_deg = 90.0f; c.elevation_deg = 10.0f; frame_points(c, scene.points, aspect); break;
        case CameraMode::kTop: c.azimuth_deg = 0.0f; c.elevation_deg = 89.0f; frame_points(c, scene.points, aspect); break;
        case CameraMode::kAuto:
            if (c.auto_azimuth) c.azimuth_deg = scene.preferred_azimuth_deg;
            frame_points(c, scene.points, aspect);
            break;
        case CameraMode::kFollow: {
            // Look at the body's middle (about the root height of the display-scale body).
            c.target = glm::vec3(scene.current_root.x, scene.floor_y + 0.9f, scene.current_root.z);
            if (c.distance <= 0.0f) c.distance = 4.0f;
            // Back off as far as needed to keep every current pose in view (several motions).
            glm::vec3 right, up, back;
            camera_basis(c, right, up, back);
            const float ty = std::tan(radians(c.fov_y_deg) * 0.5f) * (1.0f - 2.0f * std::clamp(c.frame_margin, 0.0f, 0.4f));
            const float tx = ty * aspect;
            for (const glm::vec3& p : scene.current_points) {
                const glm::vec3 d = p - c.target;
                const float x = glm::dot(d, right), y = glm::dot(d, up), z = glm::dot(d, back);
                c.distance = std::max({c.distance, z + std::abs(x) / tx, z + std::abs(y) / ty});
            }
            break;
        }
        case CameraMode::kOrbit:
            if (c.auto_target && !scene.bounds.empty()) c.target = scene.bounds.center();
            break;
    }
    return c;
}

void camera_orbit(Camera& camera, float dx_pixels, float dy_pixels) {
    if (camera.mode != CameraMode::kFollow) camera.mode = CameraMode::kOrbit;
    camera.auto_azimuth = false;
    camera.azimuth_deg = std::fmod(camera.azimuth_deg - dx_pixels * 0.4f, 360.0f);
    camera.elevation_deg = std::clamp(camera.elevation_deg + dy_pixels * 0.4f, -89.0f, 89.0f);
}

void camera_pan(Camera& camera, float dx_pixels, float dy_pixels, float viewport_height) {
    camera.mode = CameraMode::kOrbit;
    camera.auto_target = false;
    glm::vec3 right, up, back;
    camera_basis(camera, right, up, back);
    const float metres_per_pixel =
        2.0f * camera.distance * std::tan(radians(camera.fov_y_deg) * 0.5f) / std::max(1.0f, viewport_height);
    // Dragging moves the scene with the cursor: the target goes the other way.
    camera.target += (-dx_pixels * right + dy_pixels * up) * metres_per_pixel;
}

void camera_zoom(Camera& camera, float steps) {
    if (camera.mode != CameraMode::kFollow) camera.mode = CameraMode::kOrbit;
    camera.distance = std::clamp(camera.distance * std::pow(0.9f, steps), 0.2f, 500.0f);
}

}  // namespace tv
