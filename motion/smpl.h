// smpl.h: SMPL / SMPL-H joint positions mapped onto the MMM 21 joints (the TEMOS release's table).
//
// Used by the motion importer for HumanML3D-style joint arrays ([T,22,3] SMPL body joints or
// [T,52,3] SMPL-H body + hands, metres, Y up, right-handed, body facing +Z) and the 73-joint SMPL-H
// order of the TEMOS release (which has true heel vertices at 59 and 62).
// Mapping: MMM joint j takes SMPL-H joint kSmplhForMmm[j]; positions are scaled by
// 1 / kDisplayScale (SMPL metres -> MMM units) and mirrored x -> -x into the TEMOS frame (a mirror
// image of the world, see display_transform.h), so that the display transform gives back the
// original metres exactly: a body keeps its size in the viewer and the exports. (The release maps
// by 640, its renderer's 1/640 m; that puts a 1.7 m SMPL body's head joint about 15 % above the
// upper neck of the MMM data's bodies, where 1 / kDisplayScale puts it level with them.)
//
// Heels: 22/52-joint arrays have none. The heel is placed in the foot's own frame from the ankle A
// and the foot (ball) joint F: with a = F - A, L = |a|, f = a / L, side s = normalise(f x up), foot
// up n = s x f (perpendicular to f, pointing up):  heel = A - 0.13 L f - 0.56 L n.
// These ratios put the heel 5 cm behind and 6.5 cm below the ankle of a standing SMPL body (ankle
// to ball 14 cm, tilted 25 degrees down), and because they live in the foot's frame the heel lifts
// with the foot at toe-off instead of staying glued to the floor.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "motion/display_transform.h"
#include "motion/motion.h"
#include "motion/npy.h"

namespace tv {

constexpr float kSmplToMmmScale = 1.0f / kDisplayScale;

// SMPL-H (73-joint release order) index for each MMM joint 0..20.
constexpr std::array<int, kNumJoints> kSmplhForMmm = {0,  3,  9, 12, 15, 16, 18, 20, 17, 19, 21,
                                                      1,  4,  7, 59, 10, 2,  5,  8,  62, 11};

// The heel approximation described above, in whatever frame A and F are given (Y up).
glm::vec3 approximate_heel(const glm::vec3& ankle, const glm::vec3& foot);

// `joints` is frames x joints_per_frame positions in metres (Y up, right-handed); joints_per_frame
// is 22, 52 or 73 (anything else throws InputError naming `name`). Returns a TEMOS-frame motion.
Motion smpl_joints_to_motion(const std::vector<glm::vec3>& joints, int joints_per_frame, float fps,
                             const std::string& name = "<memory>");

// From an NPY array of shape [T, 22|52|73, 3]; other shapes throw InputError naming `name`.
Motion smpl_npy_to_motion(const NpyArray& array, float fps, const std::string& name);

// True when the array looks like SMPL joints ([T, 22|52|73, 3]), for the importer's dispatch.
bool is_smpl_joint_array(const NpyArray& array);

}  // namespace tv
