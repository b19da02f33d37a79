// gltf_export.h: export of MMM motions as a skinned, animated glTF 2.0 armature (.glb / .gltf).
//
// Used by `temos-viz --export out.glb|out.gltf` (app/export_cli.cpp), the GUI's export button and
// the round-trip tests. The file is built as data (a tinygltf::Model) and then serialised:
//   scene roots  "Armature": no transform; its child is the root joint; the 21 joint nodes are
//                nodes 0..20 in MMM order, named "Pelvis", "Elbow.L", ... (Blender's L/R
//                suffixes), the MMM code and index in each node's extras;
//                "Body": a small stick-figure mesh (a prism per bone, a ball per joint, every
//                vertex bound rigidly to one joint, one material per drawing chain: spine black,
//                left arm orange, right arm dark red, left leg blue, right leg teal) skinned to the
//                21 joints, inverse bind matrices from the T-pose rest skeleton; never animated.
//   animations   one per motion, named "sample_<i>", with text, seed, fact and fps in extras:
//                root translation + rotations of the 16 non-leaf joints (+ in exact mode the
//                translations of all joints), LINEAR, times k / fps seconds.
//   frame        metres, Y up, facing +Z at the first frame, floor at y = 0 (export_frame.h).
// Rotations come from rotation_solver.h. Files go through tv::write_file_atomically.
//
// Every translation unit that uses tinygltf includes it through this header, so the
// configuration macros below are the same everywhere (they change the TinyGLTF class layout).
// gltf_export.cpp holds the implementation (TINYGLTF_IMPLEMENTATION). No images are ever written
// or read, so stb_image is not needed.
#pragma once

#ifndef TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE
#endif
#ifndef TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#endif
#ifndef TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#endif
#include <tiny_gltf.h>

#include <string>
#include <vector>

#include "motion/motion.h"
#include "motion/rotation_solver.h"

namespace tv {

struct GltfExportOptions {
    bool exact = false;   // per-joint translation channels too: FK reproduces the input exactly
    double fps_out = 0;   // resample to this rate (e.g. 24, 25, 30); 0 keeps the motion's rate
};

// What an export did, for the CLI's summary line and the tests.
struct GltfExportReport {
    int animations = 0;
    std::vector<int> frames;       // per animation
    std::vector<float> fps;        // per animation
    FkError fk_error;              // FK of the written channels vs the (display-frame) input, metres
    std::vector<FkError> per_motion;
    RestSkeleton rest;
    std::vector<std::string> files;  // written paths
};

// Builds the glTF model of `motions` (TEMOS frame, any rates). Throws InputError for motions that
// cannot be exported (empty, NaN, zero-length bones).
tinygltf::Model build_gltf_model(const std::vector<Motion>& motions, const GltfExportOptions& options,
                                 GltfExportReport* report = nullptr);

// Serialises a model built by build_gltf_model (one buffer) as GLB bytes.
std::string serialise_glb(const tinygltf::Model& model);
// Serialises as pretty-printed glTF JSON referring to `bin_uri` for its buffer; `bin` receives
// the buffer bytes.
std::string serialise_gltf_json(const tinygltf::Model& model, const std::string& bin_uri, std::string* bin);

// The .bin written next to a .gltf: same directory and stem ("out.gltf" -> "out.bin").
std::string gltf_bin_path(const std::string& gltf_path);

// Writes `path` (.glb, or .gltf plus its .bin), each file atomically. The extension decides the
// form; anything else is an InputError.
GltfExportReport export_gltf(const std::string& path, const std::vector<Motion>& motions, const GltfExportOptions& options);

}  // namespace tv
