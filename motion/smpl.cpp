// smpl.cpp: SMPL/SMPL-H joints -> MMM 21 joints in the TEMOS frame.
#include "motion/smpl.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "motion/error.h"

namespace tv {
namespace {

// SMPL body joint indices used for the heel approximation.
constexpr int kSmplLeftAnkle = 7, kSmplRightAnkle = 8, kSmplLeftFoot = 10, kSmplRightFoot = 11;

bool supported_count(size_t n) { return n == 22 || n == 52 || n == 73; }

}  // namespace

glm::vec3 approximate_heel(const glm::vec3& ankle, const glm::vec3& foot) {
    const glm::vec3 a = foot - ankle;
    const float L = glm::length(a);
    if (!(L > 1e-8f)) return ankle;
    const glm::vec3 f = a / L;
    glm::vec3 side = glm::cross(f, glm::vec3(0.0f, 1.0f, 0.0f));
    glm::vec3 n;
    if (glm::length(side) < 1e-6f) {
        // Foot pointing straight up or down: no sagittal plane; fall back to "behind" = -Z.
        n = glm::vec3(0.0f, 0.0f, -1.0f);
    } else {
        side = glm::normalize(side);
        n = glm::cross(side, f);  // perpendicular to f, with a positive up component
    }
    return ankle - 0.13f * L * f - 0.56f * L * n;
}

Motion smpl_joints_to_motion(const std::vector<glm::vec3>& joints, int joints_per_frame, float fps,
                             const std::string& name) {
    if (!supported_count(static_cast<size_t>(joints_per_frame)))
        throw_input_error(name, 0,
                          "SMPL joint arrays need 22, 52 or 73 joints per frame, found " + std::to_string(joints_per_frame));
    if (joints.size() % static_cast<size_t>(joints_per_frame) != 0)
        throw_input_error(name, 0, "joint count is not a multiple of " + std::to_string(joints_per_frame));
    const int T = static_cast<int>(joints.size() / static_cast<size_t>(joints_per_frame));
    if (T == 0) throw_input_error(name, 0, "no frames");
    Motion m = make_motion(T, fps);
    for (int t = 0; t < T; ++t) {
        const glm::vec3* src = &joints[static_cast<size_t>(t) * joints_per_frame];
        for (int j = 0; j < kNumJoints; ++j) {
            int k = kSmplhForMmm[j];
            glm::vec3 p;
            if (k >= joints_per_frame) {  // heels of 22/52-joint arrays
                p = j == kLMrot ? approximate_heel(src[kSmplLeftAnkle], src[kSmplLeftFoot])
                                : approximate_heel(src[kSmplRightAnkle], src[kSmplRightFoot]);
            } else {
                p = src[k];
            }
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                throw_input_error(name, 0, "frame " + std::to_string(t) + ": non-finite joint position");
            // Right-handed world metres -> the mirrored TEMOS frame in MMM units.
            m.at(t, j) = glm::vec3(-p.x, p.y, p.z) * kSmplToMmmScale;
        }
    }
    return m;
}

bool is_smpl_joint_array(const NpyArray& array) {
    return array.shape.size() == 3 && array.shape[0] > 0 && supported_count(array.shape[1]) && array.shape[2] == 3;
}

Motion smpl_npy_to_motion(const NpyArray& array, float fps, const std::string& name) {
    if (!is_smpl_joint_array(array)) {
        std::string s = "(";
        for (size_t i = 0; i < array.shape.size(); ++i) s += (i ? ", " : "") + std::to_string(array.shape[i]);
        throw_input_error(name, 0, "NPY field 'shape': " + s + ") is not an SMPL joint array; expected (T, 22|52|73, 3)");
    }
    const int J = static_cast<int>(array.shape[1]);
    std::vector<glm::vec3> joints(array.data.size() / 3);
    for (size_t i = 0; i < joints.size(); ++i)
        joints[i] = glm::vec3(static_cast<float>(array.data[3 * i]), static_cast<float>(array.data[3 * i + 1]),
                              static_cast<float>(array.data[3 * i + 2]));
    Motion m = smpl_joints_to_motion(joints, J, fps, name);
    m.provenance.source = name;
    return m;
}

}  // namespace tv
