// retarget.h: BVH skeletons -> the MMM 21 joints in the TEMOS frame, through a joint mapping.
//
// Used by the importer (motion/import.cpp) for `--motion clip.bvh`, and by the tests. A mapping
// says, for each MMM joint, where its position comes from in the BVH's world positions
// (motion/bvh.h): one BVH joint, a point between two joints, or the MMM foot joint "Mrot" derived
// from the ankle and toe. Presets exist for the Bandai Namco Research Motion Dataset skeleton and
// the CMU (cgspeed BVH conversion) skeleton; they are detected from the joint names. A custom
// mapping is a JSON file (see parse_joint_mapping_json).
//
// What the retargeter produces, so that imported motions and the official model's motions are
// directly comparable (the TEMOS frame of motion/motion.h):
// - axes: BVH files are right-handed and Y up; the TEMOS frame is their mirror image, x -> -x
//   (a body facing +Z then has its right side at +X, as in the KIT data);
// - scale: ONE uniform factor per clip that gives the body the MMM reference leg length:
//   scale = 491 / (median over frames of thigh + shank, averaged over both legs), where 491 mm =
//   245 (thigh) + 246 (shank) of the MMM reference model (mmm-reference-model.xml, LKsegment and
//   LAsegment). Bone lengths are pose-invariant, so the factor does not depend on what the clip
//   does, and the file's units (cm for Bandai Namco, the CMU conversion's ~5.6 cm units) cancel
//   out. The root then moves about 520..530 units above the floor (median over a Bandai walk 525, a
//   CMU dance 522), in line with the KIT data (feature mean 543);
// - rate: 12.5 fps by linear resampling (motion/resample.h);
// - placement: by default the first frame's root is moved above the origin (x = z = 0); heights
//   are kept (the floor stays where the capture had it).
//
// The MMM "heel" (LMrot / RMrot): neither preset skeleton has one. In the MMM reference body,
// LMrot sits 23.8 mm in front of and 18.7 mm below the ankle, level with the toe joint 80.1 mm in
// front (LMrot_joint / LFx_joint transforms), i.e. a third of the way along the foot, not at the
// back of it; the official feature means agree (LMrot lies between LA and LF). It is placed the
// same way here, rigidly in the foot's sagittal plane: with d = toe - ankle, L = |d|, u = d / L and
// n the unit vector perpendicular to u in the vertical plane through d, pointing down,
//   Mrot = ankle + L * (0.3335 u + 0.1556 n)
// which reproduces the MMM reference point exactly and pitches with the foot at heel-strike and
// toe-off. (SMPL imports, motion/smpl.h, place an anatomical heel instead, as SMPL-H has one.)
#pragma once

#include <array>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "motion/bvh.h"
#include "motion/motion.h"
#include "motion/skeleton.h"

namespace tv {

constexpr double kMaxImportSeconds = 3 * 3600.0;   // longer clips are refused (InputError)
constexpr double kMmmReferenceLegLength = 491.0;  // thigh 245 + shank 246, MMM reference units
// The MMM Mrot placement in the foot frame (see above).
constexpr double kMrotAlongFoot = 0.3335;
constexpr double kMrotBelowFoot = 0.1556;

// Where one MMM joint's position comes from.
struct MmmSource {
    enum class Kind {
        kJoint,  // the BVH joint `a`
        kLerp,   // a + t * (b - a)
        kMrot,   // the MMM foot joint from ankle `a` and toe `b` (formula above)
    };
    Kind kind = Kind::kJoint;
    std::string a, b;
    double t = 0.0;
};

struct JointMapping {
    std::string name;  // "bandai-namco", "cmu", or the mapping file
    std::array<MmmSource, kNumJoints> sources;
};

// The presets.
const JointMapping& bandai_namco_mapping();
const JointMapping& cmu_mapping();
const std::vector<const JointMapping*>& mapping_presets();

// The first preset all of whose BVH joints exist in `bvh`, or nullptr.
const JointMapping* detect_mapping(const BvhMotion& bvh);
// Like detect_mapping, but throws InputError naming the file and the missing joints of the
// closest preset when none fits.
const JointMapping& detect_mapping_or_throw(const BvhMotion& bvh);

// Custom mapping, JSON:
//   { "base": "bandai-namco",              optional: start from a preset, override some joints
//     "joints": { "root": "Hips",          a BVH joint name
//                 "BT": {"lerp": ["Chest", "Neck", 0.5]},
//                 "LMrot": {"mrot": ["Foot_L", "Toes_L"]}, ... } }
// Without "base", all 21 MMM codes must be given. Unknown keys, unknown MMM codes, bad values:
// InputError naming `name` and the field ("map.json: joints.XY: unknown MMM joint code").
// BVH joint names are checked against a file when the mapping is applied (retarget_bvh).
JointMapping parse_joint_mapping_json(const std::string& text, const std::string& name);
JointMapping read_joint_mapping(const std::string& path);

struct RetargetOptions {
    float target_fps = kTemosFps;  // <= 0: keep the BVH's own rate
    bool recenter = true;          // first frame's root above the ground-plane origin
};

// What the retargeter decided, for --info and the tests.
struct RetargetReport {
    std::string mapping;
    double scale = 0.0;        // MMM units per BVH unit
    double leg_length = 0.0;   // median thigh + shank in BVH units
};

// The mapped MMM joints at the BVH's own rate, in BVH units and axes (no scale, no mirror),
// frames x 21, double. InputError when a mapped BVH joint does not exist (naming the mapping's field).
std::vector<glm::dvec3> map_bvh_joints(const BvhMotion& bvh, const JointMapping& mapping);

// The full retarget: map, scale, mirror into the TEMOS frame, recentre, resample.
// Sets fps, label (file stem), provenance.source/source_fps/source_frames.
Motion retarget_bvh(const BvhMotion& bvh, const JointMapping& mapping, const RetargetOptions& options = {},
                    RetargetReport* report = nullptr);

}  // namespace tv
