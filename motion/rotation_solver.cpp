// rotation_solver.cpp: closed-form rotations from MMM joint positions (see rotation_solver.h).
#include "motion/rotation_solver.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "motion/error.h"

namespace tv {
namespace {

constexpr float kMaxCoordinate = 1e7f;  // MMM units (mm of the normalised body): 10 km

// The only child of each non-leaf, non-branch joint (-1 otherwise).
int single_child(int joint) {
    switch (joint) {
        case kBP: return kBT;
        case kBT: return kBLN;
        case kLS: return kLE;
        case kLE: return kLW;
        case kRS: return kRE;
        case kRE: return kRW;
        case kLH: return kLK;
        case kLK: return kLA;
        case kLA: return kLMrot;
        case kLMrot: return kLF;
        case kRH: return kRK;
        case kRK: return kRA;
        case kRA: return kRMrot;
        case kRMrot: return kRF;
        default: return -1;
    }
}

// The limb plane that fixes the twist of a single-child joint: (a, b, c) with normal
// cross(b - a, c - b); joints of the spine have none (returns false).
bool limb_plane(int joint, int* a, int* b, int* c) {
    auto set = [&](int x, int y, int z) {
        *a = x; *b = y; *c = z;
        return true;
    };
    switch (joint) {
        case kLS: case kLE: return set(kLS, kLE, kLW);
        case kRS: case kRE: return set(kRS, kRE, kRW);
        case kLH: case kLK: return set(kLH, kLK, kLA);
        case kRH: case kRK: return set(kRH, kRK, kRA);
        case kLA: case kLMrot: return set(kLA, kLMrot, kLF);
        case kRA: case kRMrot: return set(kRA, kRMrot, kRF);
        default: return false;
    }
}

// Limb-plane normal of the rest pose. The T-pose arms and legs are straight, so the plane is a
// convention: the one a natural bend produces (elbows bend forward, knees backward), so that a
// bent limb solves to a rotation about the bone's hinge axis rather than a twist plus a bend.
glm::vec3 rest_plane_normal(int joint) {
    switch (joint) {
        case kLS: case kLE: return {0, -1, 0};            // cross(+X arm, +Z forearm forward)
        case kRS: case kRE: return {0, 1, 0};             // cross(-X arm, +Z)
        case kLH: case kLK: case kRH: case kRK: return {1, 0, 0};   // cross(-Y thigh, -Z shin back)
        default: return {-1, 0, 0};                       // feet: cross(-Y ankle-heel, +Z heel-toe)
    }
}

// Canonical T-pose direction of the bone ending at `joint` (display frame: Y up, facing +Z,
// left at +X). The branch children (BP, hips, BUN, shoulders) are not used: they come from data.
glm::vec3 canonical_direction(int joint) {
    switch (joint) {
        case kBP: case kBT: case kBLN: case kBUN: return {0, 1, 0};
        case kLS: case kLE: case kLW: return {1, 0, 0};
        case kRS: case kRE: case kRW: return {-1, 0, 0};
        case kLF: case kRF: return {0, 0, 1};
        default: return {0, -1, 0};  // hips, knees, ankles, heels
    }
}

float median(std::vector<float>& v) {
    if (v.empty()) return 0.0f;
    const size_t mid = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
    float m = v[mid];
    if (v.size() % 2 == 0) {
        const float lower = *std::max_element(v.begin(), v.begin() + static_cast<long>(mid));
        m = 0.5f * (m + lower);
    }
    return m;
}

// Rotation whose columns are (x, y, z) with y along `up` and x the part of `side` orthogonal to
// it; false when the two are (nearly) parallel or zero.
bool two_vector_frame(const glm::vec3& up, const glm::vec3& side, glm::mat3* out) {
    const float up_len = glm::length(up);
    if (!(up_len > 0.0f)) return false;
    const glm::vec3 y = up / up_len;
    glm::vec3 x = side - glm::dot(side, y) * y;
    const float x_len = glm::length(x);
    if (!(x_len > 1e-6f * std::max(1.0f, glm::length(side)))) return false;
    x /= x_len;
    *out = glm::mat3(x, y, glm::cross(x, y));
    return true;
}

// Frame from a bone direction d and a normal n (made orthogonal to d): columns (d, n, d x n).
glm::mat3 bone_frame(const glm::vec3& d, const glm::vec3& n) { return glm::mat3(d, n, glm::cross(d, n)); }

// Shortest-arc rotation taking unit a onto unit b (a half turn about some perpendicular axis when
// they are opposite).
glm::quat shortest_arc(const glm::vec3& a, const glm::vec3& b) {
    const float c = glm::dot(a, b);
    if (c < -1.0f + 1e-6f) {
        glm::vec3 axis = glm::cross(glm::vec3(1, 0, 0), a);
        if (glm::length(axis) < 1e-3f) axis = glm::cross(glm::vec3(0, 1, 0), a);
        return glm::angleAxis(3.14159265358979f, glm::normalize(axis));
    }
    const glm::vec3 axis = glm::cross(a, b);
    return glm::normalize(glm::quat(1.0f + c, axis.x, axis.y, axis.z));
}

glm::vec3 project_perpendicular(const glm::vec3& v, const glm::vec3& unit_d) { return v - glm::dot(v, unit_d) * unit_d; }

float smoothstep(float lo, float hi, float x) {
    const float t = std::clamp((x - lo) / (hi - lo), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

// Sine of the bend angle below which a limb counts as straight (its plane is noise): fully
// carried below ~1.1 degrees, fully measured above ~5.7 degrees, blended in between.
constexpr float kStraightLo = 0.02f;
constexpr float kStraightHi = 0.10f;
// Below this sine of the bend angle (30 degrees) a flipped limb plane counts as a hyperextension.
constexpr float kHyperextensionSin = 0.5f;

}  // namespace

bool joint_is_leaf(int joint) {
    return joint == kBUN || joint == kLW || joint == kRW || joint == kLF || joint == kRF;
}

void validate_motion_for_export(const Motion& motion, const std::string& what) {
    if (motion.frames() <= 0) throw InputError(what + ": empty motion (0 frames), nothing to export");
    if (motion.joints.size() != static_cast<size_t>(motion.frames()) * kNumJoints)
        throw InputError(what + ": joint array is not frames x 21");
    if (!(motion.fps > 0.0f) || !std::isfinite(motion.fps))
        throw InputError(what + ": invalid frame rate " + std::to_string(motion.fps));
    for (int t = 0; t < motion.frames(); ++t) {
        float size = 0.0f;
        for (int j = 0; j < kNumJoints; ++j) {
            const glm::vec3& p = motion.at(t, j);
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                throw InputError(what + ": frame " + std::to_string(t) + ", joint " + joint_code(j) +
                                 ": position is not a finite number (NaN or infinity)");
            // Beyond 10 km: a corrupt value, which would also make every real bone look zero-length.
            if (std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) > kMaxCoordinate)
                throw InputError(what + ": frame " + std::to_string(t) + ", joint " + joint_code(j) + ": position (" +
                                 std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.z) +
                                 ") is beyond 1e7 units (10 km) of the origin: not a body");
            if (j > 0) size = std::max(size, glm::length(p - motion.at(t, joint_parent(j))));
        }
        for (int j = 1; j < kNumJoints; ++j) {
            const float len = glm::length(motion.at(t, j) - motion.at(t, joint_parent(j)));
            if (!(len > 1e-6f * size))
                throw InputError(what + ": frame " + std::to_string(t) + ": zero-length bone " +
                                 joint_code(joint_parent(j)) + "-" + joint_code(j) +
                                 " (joints coincide, so its rotation is undefined)");
        }
    }
}

RestSkeleton build_rest_skeleton(const std::vector<const Motion*>& motions) {
    if (motions.empty()) throw InputError("no motion to build a rest skeleton from");
    std::array<std::vector<float>, kNumJoints> lengths;
    // Local offsets of the branch children in their branch frame, per component.
    const int branch_children[4] = {kLH, kRH, kLS, kRS};
    std::array<std::array<std::vector<float>, 3>, 4> local;
    for (const Motion* m : motions) {
        glm::mat3 root_frame(1.0f), neck_frame(1.0f);
        for (int t = 0; t < m->frames(); ++t) {
            for (int j = 1; j < kNumJoints; ++j)
                lengths[j].push_back(glm::length(m->at(t, j) - m->at(t, joint_parent(j))));
            two_vector_frame(m->at(t, kBP) - m->at(t, kRoot), m->at(t, kLH) - m->at(t, kRH), &root_frame);
            two_vector_frame(m->at(t, kBUN) - m->at(t, kBLN), m->at(t, kLS) - m->at(t, kRS), &neck_frame);
            for (int k = 0; k < 4; ++k) {
                const int c = branch_children[k];
                const glm::mat3& f = k < 2 ? root_frame : neck_frame;
                const glm::vec3 v = glm::transpose(f) * (m->at(t, c) - m->at(t, joint_parent(c)));
                for (int a = 0; a < 3; ++a) local[k][a].push_back(v[a]);
            }
        }
    }
    RestSkeleton rest;
    for (int j = 1; j < kNumJoints; ++j) {
        rest.bone_length[j] = median(lengths[j]);
        rest.offsets[j] = canonical_direction(j) * rest.bone_length[j];
    }
    for (int k = 0; k < 4; ++k) {
        glm::vec3 v;
        for (int a = 0; a < 3; ++a) v[a] = median(local[k][a]);
        rest.offsets[branch_children[k]] = v;
    }
    // Root on the Y axis, lowest rest joint on the floor.
    rest.offsets[kRoot] = glm::vec3(0.0f);
    rest.world[kRoot] = glm::vec3(0.0f);
    float lowest = 0.0f;
    for (int j = 1; j < kNumJoints; ++j) {
        rest.world[j] = rest.world[joint_parent(j)] + rest.offsets[j];
        lowest = std::min(lowest, rest.world[j].y);
    }
    rest.offsets[kRoot] = glm::vec3(0.0f, -lowest, 0.0f);
    for (int j = 0; j < kNumJoints; ++j) rest.world[j].y -= lowest;
    return rest;
}

SolvedMotion solve_rotations(const Motion& motion, const RestSkeleton& rest, const SolveOptions& options) {
    SolvedMotion out;
    out.fps = motion.fps;
    out.frames = motion.frames();
    out.root_translation.resize(static_cast<size_t>(out.frames));
    out.rotations.resize(static_cast<size_t>(out.frames) * kNumJoints);
    if (options.exact) out.translations.resize(static_cast<size_t>(out.frames) * kNumJoints);

    std::array<glm::vec3, kNumJoints> prev_normal{};
    std::array<bool, kNumJoints> have_prev_normal{};
    glm::mat3 prev_root(1.0f), prev_neck(1.0f);
    std::array<glm::mat3, kNumJoints> world;

    for (int t = 0; t < out.frames; ++t) {
        auto P = [&](int j) { return motion.at(t, j); };
        for (int j = 0; j < kNumJoints; ++j) {
            const int p = joint_parent(j);
            if (j == kRoot || j == kBLN) {
                glm::mat3 frame;
                glm::mat3& prev = j == kRoot ? prev_root : prev_neck;
                const bool ok = j == kRoot ? two_vector_frame(P(kBP) - P(kRoot), P(kLH) - P(kRH), &frame)
                                           : two_vector_frame(P(kBUN) - P(kBLN), P(kLS) - P(kRS), &frame);
                // Spine parallel to the hip/shoulder axis cannot happen for a body; keep the last frame.
                world[j] = ok ? frame : prev;
                prev = world[j];
                continue;
            }
            if (joint_is_leaf(j)) {
                world[j] = world[p];
                continue;
            }
            const int c = single_child(j);
            const glm::vec3 d0 = glm::normalize(rest.offsets[c]);
            const glm::vec3 d = glm::normalize(P(c) - P(j));
            // Bone direction reached from the parent by the shortest arc (no twist of its own).
            const glm::quat arc = shortest_arc(world[p] * d0, d);
            int a, b, cc;
            if (!limb_plane(j, &a, &b, &cc)) {
                world[j] = glm::mat3_cast(arc) * world[p];
                continue;
            }
            const glm::vec3 n0 = rest_plane_normal(j);
            const glm::vec3 u = P(b) - P(a), v = P(cc) - P(b);
            const glm::vec3 cr = glm::cross(u, v);
            const float sin_bend = glm::length(cr) / (glm::length(u) * glm::length(v));
            // The carried twist: last frame's plane normal, kept in the parent's frame so that it
            // turns with the body, or on the first frame the rest normal brought along by the
            // parent and the shortest arc.
            glm::vec3 carried = have_prev_normal[j] ? project_perpendicular(world[p] * prev_normal[j], d) : glm::vec3(0.0f);
            if (glm::length(carried) < 1e-4f) carried = glm::mat3_cast(arc) * (world[p] * n0);
            carried = glm::normalize(project_perpendicular(carried, d));
            glm::vec3 n = carried;
            const float w = smoothstep(kStraightLo, kStraightHi, sin_bend);
            if (w > 0.0f) {
                glm::vec3 measured = glm::normalize(project_perpendicular(cr, d));
                // A plane normal that turns by more than 90 degrees in one frame is a bend passing
                // through straight (an elbow or knee hyperextending), not a half-turn twist: keep
                // it on the side of the carried normal. Positions do not depend on the twist, so
                // this costs nothing in FK error. Feet are rigid triangles (ankle, heel, toe) whose
                // side can only flip through noise or a degenerate heel placement: always kept.
                const bool rigid_plane = j == kLA || j == kLMrot || j == kRA || j == kRMrot;
                if (glm::dot(measured, carried) < 0.0f && (rigid_plane || sin_bend < kHyperextensionSin)) measured = -measured;
                const glm::vec3 mixed = (1.0f - w) * carried + w * measured;
                n = glm::length(mixed) > 1e-3f ? glm::normalize(mixed) : (w >= 0.5f ? measured : carried);
            }
            prev_normal[j] = glm::transpose(world[p]) * n;  // in the parent's frame
            have_prev_normal[j] = true;
            world[j] = bone_frame(d, n) * glm::transpose(bone_frame(d0, n0));
        }
        // Local rotations, unit, in the hemisphere of the previous frame.
        glm::quat* q = &out.rotations[static_cast<size_t>(t) * kNumJoints];
        for (int j = 0; j < kNumJoints; ++j) {
            const int p = joint_parent(j);
            if (joint_is_leaf(j)) {
                q[j] = glm::quat(1, 0, 0, 0);
                continue;
            }
            const glm::mat3 local = p < 0 ? world[j] : glm::transpose(world[p]) * world[j];
            q[j] = glm::normalize(glm::quat_cast(local));
            const glm::quat ref = t > 0 ? out.rotations[static_cast<size_t>(t - 1) * kNumJoints + j] : glm::quat(1, 0, 0, 0);
            if (glm::dot(q[j], ref) < 0.0f) q[j] = -q[j];
        }
        out.root_translation[static_cast<size_t>(t)] = P(kRoot);
        if (options.exact) {
            // Translations against the world rotations the quaternions produce (not the matrices
            // above), so that FK from the stored channels reproduces the input to float precision.
            std::array<glm::quat, kNumJoints> wq;
            glm::vec3* tr = &out.translations[static_cast<size_t>(t) * kNumJoints];
            for (int j = 0; j < kNumJoints; ++j) {
                const int p = joint_parent(j);
                wq[j] = p < 0 ? q[j] : wq[p] * q[j];
                tr[j] = p < 0 ? P(j) : glm::inverse(wq[p]) * (P(j) - P(p));
            }
        }
    }
    return out;
}

void forward_kinematics_frame(const RestSkeleton& rest, const glm::vec3& root_translation, const glm::quat* rotations,
                              const glm::vec3* translations, glm::vec3* out) {
    std::array<glm::quat, kNumJoints> wq;
    for (int j = 0; j < kNumJoints; ++j) {
        const int p = joint_parent(j);
        if (p < 0) {
            wq[j] = rotations[j];
            out[j] = root_translation;
            continue;
        }
        const glm::vec3 offset = translations ? translations[j] : rest.offsets[j];
        out[j] = out[p] + wq[p] * offset;
        wq[j] = wq[p] * rotations[j];
    }
}

std::vector<glm::vec3> forward_kinematics(const RestSkeleton& rest, const SolvedMotion& solved) {
    std::vector<glm::vec3> out(static_cast<size_t>(solved.frames) * kNumJoints);
    for (int t = 0; t < solved.frames; ++t) {
        const size_t base = static_cast<size_t>(t) * kNumJoints;
        forward_kinematics_frame(rest, solved.root_translation[static_cast<size_t>(t)], &solved.rotations[base],
                                 solved.exact() ? &solved.translations[base] : nullptr, &out[base]);
    }
    return out;
}

FkError compare_positions(const std::vector<glm::vec3>& expected, const std::vector<glm::vec3>& actual) {
    FkError e;
    if (expected.size() != actual.size()) throw std::invalid_argument("compare_positions: sizes differ");
    const size_t frames = expected.size() / kNumJoints;
    if (frames == 0) return e;
    double total = 0.0;
    for (size_t t = 0; t < frames; ++t)
        for (int j = 0; j < kNumJoints; ++j) {
            const size_t i = t * kNumJoints + static_cast<size_t>(j);
            const double d = glm::length(glm::dvec3(expected[i]) - glm::dvec3(actual[i]));
            e.joint_mean[j] += d;
            e.joint_max[j] = std::max(e.joint_max[j], d);
            e.max = std::max(e.max, d);
            total += d;
        }
    for (int j = 0; j < kNumJoints; ++j) e.joint_mean[j] /= static_cast<double>(frames);
    e.mean = total / static_cast<double>(frames * kNumJoints);
    return e;
}

}  // namespace tv
