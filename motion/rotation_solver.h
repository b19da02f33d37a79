// rotation_solver.h: joint rotations solved from joint positions, for the glTF and BVH exporters.
//
// TEMOS (and every positions-only motion source) gives 21 joint positions per frame; animation
// tools want an armature: a rest pose plus one rotation per joint and frame. This solver builds
//   * a canonical T-pose rest skeleton (not the first frame): arms straight out along +-X, legs
//     straight down, spine and neck straight up, feet flat with the toes forward; bone lengths are
//     the median over all frames of all given motions, and the pelvis and shoulder girdle keep their
//     real shape (the median of the hip/shoulder offsets in the root / lower-neck frame);
//   * per frame, top-down, in closed form (no iterations, no optimiser):
//       - root and lower neck (BLN), the joints with three children: a frame from two vectors
//         (spine resp. neck direction, and the hip resp. shoulder axis);
//       - limb joints (shoulder, elbow, hip, knee, ankle, heel): the rotation taking the rest bone
//         direction onto the current one, with the twist about the bone taken from the limb plane
//         (shoulder-elbow-wrist, hip-knee-ankle, ankle-heel-toe); where the limb is straight the
//         plane is undefined and the previous frame's twist is carried (blended smoothly in over
//         the last few degrees of bend, so near-straight noise does not spin the bone);
//       - lower spine joints (BP, BT), which have no limb plane: the shortest arc relative to the
//         parent (no extra twist; the BLN frame takes the rest);
//       - leaves (head, wrists, toes): identity.
//     Quaternions are unit and each is kept in the hemisphere of its predecessor, because Blender
//     and others interpolate quaternion components linearly.
//   * optionally ("exact"), per-joint local translations too, so forward kinematics reproduces
//     the input positions to float precision even where bone lengths vary over time.
//
// Accuracy (FK of the solved channels against the input; tests/motion/*_test.cpp):
//   rigid synthetic bodies: < 1e-5 m; exact mode: < 1e-5 m whatever the input;
//   the 174 Bandai Namco 1 clips (imported, retargeted): mean 0.17 cm, max 7.4 cm without exact
//   mode (the shoulders: MMM has no clavicle, so a shrug moves LS/RS inside the lower-neck frame
//   and the arm follows translated; legs and spine stay under 2.5 cm), 0 with exact mode.
//   Smoothness there: median local change 0.7 degrees per 12.5-fps frame, 99.9 % under 86.
//
// Coordinates: the solver works in whatever frame the positions are in, but the canonical rest
// pose assumes the display/glTF frame: Y up, the body facing +Z, its left side at +X. The
// exporters therefore apply the display transform first (display_transform.h) and solve in metres.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "motion/motion.h"

namespace tv {

// The rest (bind) pose: all local rotations identity.
struct RestSkeleton {
    // Local rest translation of each joint relative to its parent; for the root, its rest position
    // (on the Y axis, at the height that puts the lowest rest joint on the floor y = 0).
    std::array<glm::vec3, kNumJoints> offsets{};
    // World rest position of each joint (the inverse bind matrices translate by minus these).
    std::array<glm::vec3, kNumJoints> world{};
    // Median length of the bone ending at each joint (0 for the root).
    std::array<float, kNumJoints> bone_length{};
};

// Solved animation of one motion on a RestSkeleton.
struct SolvedMotion {
    float fps = kTemosFps;
    int frames = 0;
    std::vector<glm::vec3> root_translation;  // frames: world position of the root joint
    std::vector<glm::quat> rotations;          // frames x 21: local rotations, identity at leaves
    // frames x 21: local translations of every joint relative to its parent (root: = root
    // translation). Filled in exact mode only; otherwise empty and the rest offsets apply.
    std::vector<glm::vec3> translations;
    bool exact() const { return !translations.empty(); }
    const glm::quat& rotation(int frame, int joint) const {
        return rotations[static_cast<size_t>(frame) * kNumJoints + joint];
    }
};

struct SolveOptions {
    bool exact = false;  // also solve per-joint translations (FK then reproduces the input)
};

// Forward-kinematics error of a solved motion against the positions it was solved from.
struct FkError {
    double mean = 0.0;  // over all frames and joints, in the units of the positions
    double max = 0.0;
    std::array<double, kNumJoints> joint_mean{};
    std::array<double, kNumJoints> joint_max{};
};

// Checks that a motion can be solved and exported: at least one frame, finite positions, no
// zero-length bone in any frame. Throws InputError naming `what` (a file or motion label), the
// frame and the joints.
void validate_motion_for_export(const Motion& motion, const std::string& what);

// Joints with a local rotation (non-leaves) and the leaves, in MMM order.
bool joint_is_leaf(int joint);

// The canonical T-pose rest skeleton for a set of motions (one skeleton shared by all, e.g. the
// samples of one prompt exported into one file). Motions must pass validate_motion_for_export.
RestSkeleton build_rest_skeleton(const std::vector<const Motion*>& motions);

// Solves the rotations (and, in exact mode, translations) of `motion` on `rest`.
SolvedMotion solve_rotations(const Motion& motion, const RestSkeleton& rest, const SolveOptions& options = {});

// World joint positions (frames x 21) of a solved motion: the glTF/BVH forward kinematics.
std::vector<glm::vec3> forward_kinematics(const RestSkeleton& rest, const SolvedMotion& solved);
// World positions of one frame from explicit local rotations/translations (translations may be
// null: rest offsets; root_translation is the root's world position).
void forward_kinematics_frame(const RestSkeleton& rest, const glm::vec3& root_translation, const glm::quat* rotations,
                              const glm::vec3* translations, glm::vec3* out_positions);

// Per-joint distance between two position arrays of equal size (frames x 21).
FkError compare_positions(const std::vector<glm::vec3>& expected, const std::vector<glm::vec3>& actual);

}  // namespace tv
