// bvh.h: a reader for Biovision Hierarchy (BVH) motion files, and their forward kinematics.
//
// Used by the importer (motion/import.cpp) and the retargeter (motion/retarget.h), which maps the
// world positions computed here onto the MMM 21 joints. The reader accepts any hierarchy (ROOT /
// JOINT / End Site, any nesting, several ROOTs), 0..6 distinct channels per joint in any order
// (Xposition .. Zrotation; typically 6 on the root and 3 or 6 elsewhere), `Frames:` and
// `Frame Time:`; units are left as the file has them.
//
// Conventions (what BVH means, and what Blender, MotionBuilder and the CMU conversion assume):
// - a joint's local transform is T(translation) * R, where R is the product of the rotation channels
//   IN THE ORDER THEY ARE LISTED (intrinsic rotations: "Zrotation Xrotation Yrotation" gives
//   R = Rz * Rx * Ry acting on column vectors), angles in degrees;
// - the translation is the OFFSET, except that a position channel, when present, REPLACES the
//   OFFSET component of its axis (the Bandai Namco files give every joint 6 channels whose positions
//   repeat the offsets, and the root's are the absolute position; adding them would double them);
// - an End Site is kept as a channel-less joint named "<parent>_End", so mappings can use tips.
// Every malformed input throws InputError "file:line: what" (see motion/error.h).
#pragma once

#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace tv {

enum class BvhChannel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

// "Xposition", ... as BVH spells them.
const char* bvh_channel_name(BvhChannel channel);

struct BvhJoint {
    std::string name;
    int parent = -1;                  // index into BvhMotion::joints; -1 for the root
    glm::dvec3 offset{0.0};           // OFFSET, in the file's units
    std::vector<BvhChannel> channels; // in file order
    int first_channel = 0;            // index of its first value in a frame line
    bool end_site = false;
    int line = 0;                     // line of its ROOT/JOINT/End Site keyword, for messages
};

struct BvhMotion {
    std::string source;               // file path (or the name given to parse_bvh)
    std::vector<BvhJoint> joints;     // depth-first, parents always before their children
    int num_channels = 0;             // values per frame line
    int frames = 0;
    double frame_time = 0.0;          // seconds per frame, 1e-5 .. 60 (others are rejected)
    std::vector<double> values;       // frames x num_channels, row-major

    double fps() const { return 1.0 / frame_time; }
    double duration_seconds() const { return frames * frame_time; }  // as the header states it
    // Index of the joint with exactly this name, or -1.
    int find_joint(const std::string& name) const;
    const double* frame_values(int frame) const { return values.data() + static_cast<size_t>(frame) * num_channels; }
};

// Parses BVH text. `source` names the text in error messages ("file.bvh:12: ...").
BvhMotion parse_bvh(const std::string& text, const std::string& source);
// Reads and parses a file (InputError when missing or malformed).
BvhMotion read_bvh(const std::string& path);

// World positions of every joint (End Sites included) for every frame: frames x joints.size(),
// row-major by frame, in the file's units and axes. Double precision: the round-trip tests ask for
// errors far below a float's resolution at these magnitudes.
std::vector<glm::dvec3> bvh_world_positions(const BvhMotion& motion);

}  // namespace tv
