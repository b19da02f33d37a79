// skeleton.cpp: tables of the MMM 21-joint skeleton (TEMOS reference, section 1).
#include "motion/skeleton.h"

#include <stdexcept>

namespace tv {
namespace {

struct JointInfo {
    const char* code;
    const char* display_name;
    int parent;
    Side side;
    Chain chain;
    int mirror;
};

const JointInfo kJoints[kNumJoints] = {
    {"root",  "Pelvis",     -1, Side::Center, kSpine,    kRoot},
    {"BP",    "Spine",       0, Side::Center, kSpine,    kBP},
    {"BT",    "Chest",       1, Side::Center, kSpine,    kBT},
    {"BLN",   "Neck",        2, Side::Center, kSpine,    kBLN},
    {"BUN",   "Head",        3, Side::Center, kSpine,    kBUN},
    {"LS",    "Shoulder.L",  3, Side::Left,   kLeftArm,  kRS},
    {"LE",    "Elbow.L",     5, Side::Left,   kLeftArm,  kRE},
    {"LW",    "Wrist.L",     6, Side::Left,   kLeftArm,  kRW},
    {"RS",    "Shoulder.R",  3, Side::Right,  kRightArm, kLS},
    {"RE",    "Elbow.R",     8, Side::Right,  kRightArm, kLE},
    {"RW",    "Wrist.R",     9, Side::Right,  kRightArm, kLW},
    {"LH",    "Hip.L",       0, Side::Left,   kLeftLeg,  kRH},
    {"LK",    "Knee.L",     11, Side::Left,   kLeftLeg,  kRK},
    {"LA",    "Ankle.L",    12, Side::Left,   kLeftLeg,  kRA},
    {"LMrot", "Heel.L",     13, Side::Left,   kLeftLeg,  kRMrot},
    {"LF",    "Toe.L",      14, Side::Left,   kLeftLeg,  kRF},
    {"RH",    "Hip.R",       0, Side::Right,  kRightLeg, kLH},
    {"RK",    "Knee.R",     16, Side::Right,  kRightLeg, kLK},
    {"RA",    "Ankle.R",    17, Side::Right,  kRightLeg, kLA},
    {"RMrot", "Heel.R",     18, Side::Right,  kRightLeg, kLMrot},
    {"RF",    "Toe.R",      19, Side::Right,  kRightLeg, kLF},
};

const JointInfo& info(int joint) {
    if (joint < 0 || joint >= kNumJoints) throw std::out_of_range("MMM joint index out of range");
    return kJoints[joint];
}

}  // namespace

const char* joint_code(int joint) { return info(joint).code; }
const char* joint_display_name(int joint) { return info(joint).display_name; }
int joint_parent(int joint) { return info(joint).parent; }
Side joint_side(int joint) { return info(joint).side; }
Chain joint_chain(int joint) { return info(joint).chain; }
int joint_mirror(int joint) { return info(joint).mirror; }

const std::vector<int>& chain_joints(Chain chain) {
    static const std::vector<int> kChains[kNumChains] = {
        {0, 1, 2, 3, 4}, {3, 5, 6, 7}, {3, 8, 9, 10}, {0, 11, 12, 13, 14, 15}, {0, 16, 17, 18, 19, 20},
    };
    if (chain < 0 || chain >= kNumChains) throw std::out_of_range("MMM chain index out of range");
    return kChains[chain];
}

int joint_from_code(const std::string& code) {
    for (int j = 0; j < kNumJoints; ++j)
        if (code == kJoints[j].code) return j;
    return -1;
}

}  // namespace tv
