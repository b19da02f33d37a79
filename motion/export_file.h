// export_file.h: one motion file export chosen by extension, for every front end (the headless
// `--export FILE`, app/export_cli.cpp, and the window's Export button).
//
//   .npy  joints as the official sampling scripts write them: float64, TEMOS frame (MMM units, Y
//         up, mirrored as in KIT), 100 fps (12.5-fps motions upsampled x8 by linear interpolation:
//         (T-1)*8+1 frames); shape [frames,21,3] for one motion, [N,frames,21,3] for N (samples of
//         one prompt, an interpolation strip), which needs equal lengths.
//         With `features`: the 64 TEMOS "rifke" features, UNNORMALISED (the decoder's output after
//         un-normalising; official knees+elbows heading), float32, 12.5 fps: [T,64] or [N,T,64].
//   .glb / .gltf  skinned armature + animations (motion/gltf_export.h); `exact`, `fps_out`.
//   .bvh  one motion per file (motion/bvh_export.h): N motions go to stem_0.bvh ... stem_{N-1}.bvh;
//         `exact`, `fps_out`.
#pragma once

#include <string>
#include <vector>

#include "motion/motion.h"
#include "motion/rotation_solver.h"

namespace tv {

struct ExportFileOptions {
    bool features = false;  // .npy only
    bool exact = false;     // .glb/.gltf/.bvh only
    double fps_out = 0;     // .glb/.gltf/.bvh only; 0 keeps each motion's rate
};

// What was written, for the front ends' summaries.
struct ExportFileReport {
    std::vector<std::string> files;
    std::vector<size_t> npy_shape;     // .npy
    std::vector<FkError> per_motion;   // .glb/.gltf/.bvh: FK of the written channels, metres
};

// Checks the request before any motion exists (extension, option combination, output path), so a
// bad one fails at once and nothing is written. InputError names the option (as the CLI spells it)
// or the path.
void check_export_file_request(const std::string& path, const ExportFileOptions& options);

// Writes `motions` (TEMOS frame, any rates) to `path` as its extension says, all files or none
// (motion/output_transaction.h). InputError for bad input (empty, NaN, unequal lengths in one .npy).
ExportFileReport export_motions_to_file(const std::string& path, const std::vector<Motion>& motions,
                                        const ExportFileOptions& options);

}  // namespace tv
