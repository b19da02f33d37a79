// import.h: load any supported motion file into the TEMOS frame at 12.5 fps.
//
// Used by the CLI (`--motion FILE` for --info, --export, --render), the GUI's file loader and the
// tests. Dispatch is by extension, then by the array's shape:
//   .bvh            BVH of any skeleton with a joint-mapping preset (Bandai Namco, CMU) or a custom
//                   mapping (ImportOptions::mapping_path); retargeted, scaled to the MMM body and
//                   resampled to 12.5 fps (motion/retarget.h)
//   .npy [T,21,3]   MMM joints in the TEMOS frame at 100 fps (the official sampling output), or
//        [T,63]     the same flattened; decimated by 8 as the release does
//   .npy [T,22|52|73,3]  SMPL / SMPL-H joints in metres (motion/smpl.h); [T,22|52,3] are taken as
//                   HumanML3D at 20 fps, [T,73,3] (the release's SMPL-H order) at 100 fps, unless
//                   ImportOptions::npy_fps says otherwise; resampled to 12.5 fps
//   .npy [T,64]     TEMOS features at 12.5 fps, normalised with the official kit-mmm-xyz
//                   statistics or not: a median |root height| (dim 0) above 50 means unnormalised
//                   (raw root heights are ~500 units, normalised ones a few std around 0)
//   *_fke.csv       KIT fke joints at 100 Hz (motion/kit.h); decimated by 8
// Every result has label (file stem), provenance.source (the path) and provenance.source_fps /
// source_frames (the file's own rate and length) set. Errors: InputError naming the file.
#pragma once

#include <string>

#include "motion/motion.h"

namespace tv {

struct ImportOptions {
    std::string mapping_path;  // BVH: a JSON joint mapping (motion/retarget.h); "": detect a preset
    float npy_fps = 0.0f;      // SMPL/MMM joint arrays: the file's rate; 0: the default by shape
    bool recenter = true;      // BVH: first frame's root above the ground-plane origin
};

Motion load_motion_file(const std::string& path);
Motion load_motion_file(const std::string& path, const ImportOptions& options);

// Whether load_motion_file reads files of this name (.bvh, .npy, *_fke.csv; any case).
bool is_motion_file_name(const std::string& path);
// The label load_motion_file gives the file's motion: the file name without its motion extension
// ("walk.bvh" -> "walk", "00001_fke.csv" -> "00001").
std::string motion_file_label(const std::string& path);

}  // namespace tv
