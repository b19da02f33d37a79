// skeleton.h: the MMM 21-joint skeleton of KIT Motion-Language, the one TEMOS works on.
//
// Used by every layer: the features and metrics (motion/), the renderer's bones and colours,
// the glTF/BVH exporters' joint names. Indices, parents and chains follow the TEMOS release
// (Petrovich et al., ECCV 2022) and the KIT MMM model.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace tv {

constexpr int kNumJoints = 21;

enum Joint : int {
    kRoot = 0, kBP = 1, kBT = 2, kBLN = 3, kBUN = 4,
    kLS = 5, kLE = 6, kLW = 7,
    kRS = 8, kRE = 9, kRW = 10,
    kLH = 11, kLK = 12, kLA = 13, kLMrot = 14, kLF = 15,
    kRH = 16, kRK = 17, kRA = 18, kRMrot = 19, kRF = 20,
};

// The five drawing chains, in the order of the paper's figures and colours.
enum Chain : int { kSpine = 0, kLeftArm = 1, kRightArm = 2, kLeftLeg = 3, kRightLeg = 4 };
constexpr int kNumChains = 5;

enum class Side { Center, Left, Right };

// MMM codes ("root", "BP", ..., "RF").
const char* joint_code(int joint);
// Readable names with Blender's L/R suffixes ("Pelvis", "Elbow.L", ...), used by exporters.
const char* joint_display_name(int joint);
// -1 for the root.
int joint_parent(int joint);
Side joint_side(int joint);
// Chain that owns the bone ending at `joint` (the root belongs to the spine).
Chain joint_chain(int joint);
// Joint indices of each chain, e.g. spine = {0,1,2,3,4}, left arm = {3,5,6,7}.
const std::vector<int>& chain_joints(Chain chain);
// Joint with the given MMM code, or -1.
int joint_from_code(const std::string& code);
// The left/right counterpart of a joint (itself for the centre line), for mirroring.
int joint_mirror(int joint);

// The top of the head above BUN (the upper neck, the skeleton's last spine joint), in MMM units:
// the MMM reference model's head segment, 130 of the normalised 1000-unit body. The 21 joints stop
// at the neck, so the head is drawn and exported as a ball of this diameter on top of BUN.
constexpr float kMmmHeadLength = 130.0f;

// Foot joints the floor and foot-contact logic looks at: heels and toes.
constexpr std::array<int, 4> kFootJoints = {kLMrot, kLF, kRMrot, kRF};

}  // namespace tv
