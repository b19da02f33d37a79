// bvh_export.h: export of MMM motions as Biovision Hierarchy (BVH) files.
//
// Used by `temos-viz --export out.bvh` (app/export_cli.cpp) and the round-trip tests. BVH is what
// animators and retargeting tools (Blender, MotionBuilder, Rokoko, ...) take most often. The file
// carries the same solved rotations as the glTF export (rotation_solver.h) on the same canonical
// T-pose rest skeleton:
//   HIERARCHY  the 21 MMM joints named as in glTF ("Pelvis", "Elbow.L", ...), OFFSETs from the rest
//              pose; ROOT Pelvis with 6 channels (Xposition Yposition Zposition Zrotation
//              Xrotation Yrotation), every other joint 3 (Zrotation Xrotation Yrotation: R = Rz Rx Ry
//              on column vectors, degrees); the five leaves (Head, Wrist.L/R, Toe.L/R) are joints
//              too, so tools keep their names, always at zero rotation, each closed by an End Site
//              half its bone's length further along the bone;
//   MOTION     one line per frame at the motion's rate or --fps-out.
// Exact mode (--exact): every joint gets 6 channels, its local translation (position channels
// replace the OFFSET, as MotionBuilder and the Bandai Namco files use them) before the rotations,
// so the file reproduces the input positions even where bone lengths vary over time.
// Frame: the export frame of export_frame.h (Y up, facing +Z at the first frame, floor at 0) in
// CENTIMETRES, the unit of most BVH data (Bandai Namco, Mixamo, MotionBuilder); Blender: import with
// scale 0.01. One motion per file: several motions go to name_0.bvh, name_1.bvh, ...
#pragma once

#include <string>
#include <vector>

#include "motion/motion.h"
#include "motion/rotation_solver.h"

namespace tv {

constexpr double kBvhUnitsPerMetre = 100.0;  // centimetres

struct BvhExportOptions {
    double fps_out = 0;  // resample to this rate; 0 keeps the motion's rate
    bool exact = false;  // per-joint position channels too (see above)
};

struct BvhExportReport {
    std::vector<std::string> files;
    std::vector<FkError> per_motion;  // FK of the written angles vs the input, metres
    std::vector<RestSkeleton> rest;   // per file (metres)
};

// BVH text of one solved motion on its rest skeleton (both in metres, export frame); exact mode
// when the solved motion has translations.
std::string bvh_text(const RestSkeleton& rest, const SolvedMotion& solved);

// The files an export of `count` motions to `path` writes: `path` itself for one motion,
// stem_0.bvh, stem_1.bvh, ... for several.
std::vector<std::string> bvh_output_paths(const std::string& path, size_t count);

// Validates, solves and writes every motion (each file atomically). InputError for bad input or
// an unwritable path; all paths are checked before anything is written.
BvhExportReport export_bvh(const std::string& path, const std::vector<Motion>& motions, const BvhExportOptions& options);

}  // namespace tv
