// export_cli.cpp: `--export FILE`, chosen by extension.
//
//   .npy  joints as the official sampling scripts write them: float64, TEMOS frame (MMM units, Y
//         up, mirrored as in KIT), 100 fps (12.5-fps motions upsampled x8 by linear interpolation:
//         (T-1)*8+1 frames); shape [frames,21,3] for one motion, [N,frames,21,3] for N (samples of
//         one prompt, an interpolation strip), which needs equal lengths.
//         With --features: the 64 TEMOS "rifke" features, UNNORMALISED (the decoder's output after
//         un-normalising; official knees+elbows heading), float32, 12.5 fps: [T,64] or [N,T,64].
//   .glb / .gltf  skinned armature + animations (motion/gltf_export.h); --exact, --fps-out.
//   .bvh  one motion per file (motion/bvh_export.h): N motions go to stem_0.bvh ... stem_{N-1}.bvh;
//         --exact, --fps-out.
// check_export_request runs before any motion is generated or loaded, so a bad extension, flag
// combination or output path fails at once (exit 2) and nothing is written.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/commands.h"
#include "motion/bvh_export.h"
#include "motion/error.h"
#include "motion/export_frame.h"
#include "motion/features.h"
#include "motion/file_io.h"
#include "motion/gltf_export.h"
#include "motion/npy.h"
#include "motion/resample.h"

namespace tv {
namespace {

// 12.5 fps -> 100 fps exactly as the release (x8 linear); other rates by linear resampling.
Motion to_kit_rate(const Motion& m) {
    if (std::fabs(m.fps - kKitFps) < 1e-3f) return m;
    if (std::fabs(m.fps - kTemosFps) < 1e-3f) return upsample_linear(m, 8);
    return resample_linear(m, kKitFps);
}

Motion to_temos_rate(const Motion& m) {
    if (std::fabs(m.fps - kTemosFps) < 1e-3f) return m;
    return resample_linear(m, kTemosFps);
}

void check_finite_and_nonempty(const std::vector<Motion>& motions) {
    if (motions.empty()) throw InputError("--export: no motion to export");
    for (size_t i = 0; i < motions.size(); ++i) {
        const Motion& m = motions[i];
        const std::string name = export_motion_name(m, static_cast<int>(i));
        if (m.frames() <= 0) throw InputError(name + ": empty motion (0 frames), nothing to export");
        for (int t = 0; t < m.frames(); ++t)
            for (int j = 0; j < kNumJoints; ++j) {
                const glm::vec3& p = m.at(t, j);
                if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                    throw InputError(name + ": frame " + std::to_string(t) + ", joint " + joint_code(j) +
                                     ": position is not a finite number (NaN or infinity)");
            }
    }
}

// Stacks per-motion arrays of identical shape into [N, ...] (or returns the single one as is).
NpyArray stack(const std::vector<NpyArray>& arrays, const std::vector<Motion>& motions, const std::string& path,
               const char* what, float fps) {
    if (arrays.size() == 1) return arrays[0];
    for (size_t i = 1; i < arrays.size(); ++i) {
        if (arrays[i].shape != arrays[0].shape) {
            std::string lengths;
            for (size_t k = 0; k < motions.size(); ++k)
                lengths += (k ? ", " : "") + std::to_string(arrays[k].shape[0]);
            char rate[32];
            std::snprintf(rate, sizeof rate, "%g", fps);
            throw_input_error(path, 0,
                              std::string("the ") + std::to_string(arrays.size()) + " motions have different lengths (" + lengths +
                                  " frames at " + rate + " fps); a stacked [N,frames," + what +
                                  "] array needs equal lengths: export them one at a time, or generate with one --duration");
        }
    }
    NpyArray out;
    out.dtype = arrays[0].dtype;
    out.shape = arrays[0].shape;
    out.shape.insert(out.shape.begin(), arrays.size());
    for (const NpyArray& a : arrays) out.data.insert(out.data.end(), a.data.begin(), a.data.end());
    return out;
}

void export_npy(const std::vector<Motion>& motions, const CliParams& params) {
    check_finite_and_nonempty(motions);
    std::vector<NpyArray> arrays;
    const bool features = params.export_features;
    for (const Motion& m : motions)
        arrays.push_back(features ? features_to_npy(motion_to_features(to_temos_rate(m))) : motion_to_npy(to_kit_rate(m)));
    const NpyArray out = stack(arrays, motions, params.export_path, features ? "64" : "21,3", features ? kTemosFps : kKitFps);
    write_npy_file(params.export_path, out, features ? NpyDtype::kFloat32 : NpyDtype::kFloat64);
    std::string shape;
    for (size_t d : out.shape) shape += (shape.empty() ? "" : ",") + std::to_string(d);
    std::fprintf(stderr, "temos-viz: wrote %s: %s [%s], %s at %g fps, TEMOS frame\n", params.export_path.c_str(),
                 features ? "float32" : "float64", shape.c_str(), features ? "unnormalised features" : "joints",
                 features ? kTemosFps : kKitFps);
}

void print_fk_summary(const std::string& path, size_t motions, const std::vector<FkError>& errors, bool exact) {
    double mean = 0.0, max = 0.0;
    for (const FkError& e : errors) {
        mean += e.mean / static_cast<double>(errors.size());
        max = std::max(max, e.max);
    }
    std::fprintf(stderr, "temos-viz: wrote %s: %zu motion%s; FK error of the solved rotations%s: mean %.3f cm, max %.3f cm%s\n",
                 path.c_str(), motions, motions == 1 ? "" : "s", exact ? " (exact mode)" : "", 100.0 * mean, 100.0 * max,
                 // Rotations on a fixed skeleton cannot follow bones whose length changes over time.
                 !exact && max > 0.02 ? " (bone lengths vary over the motion; --exact reproduces the positions)" : "");
}

}  // namespace

void check_export_request(const CliParams& params) {
    const std::string& path = params.export_path;
    const std::string ext = file_extension(path);
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) check_output_path(path);  // "is a directory", not "no extension"
    if (ext != ".npy" && ext != ".glb" && ext != ".gltf" && ext != ".bvh")
        throw InputError("--export " + path + ": unknown extension '" + ext + "' (use .npy, .glb, .gltf or .bvh)");
    if (params.export_features && ext != ".npy")
        throw InputError("--features: only with an .npy export (got '" + ext + "')");
    if (params.exact && ext == ".npy")
        throw InputError("--exact: only with a .glb/.gltf/.bvh export (NPY holds the positions themselves)");
    if (params.fps_out > 0 && ext == ".npy")
        throw InputError("--fps-out: not with .npy (joints are written at 100 fps like the official scripts, features at 12.5 fps)");
    check_output_path(path);
    if (ext == ".gltf") check_output_path(gltf_bin_path(path));
}

void export_motions(const std::vector<Motion>& motions, const CliParams& params) {
    check_export_request(params);
    const std::string& path = params.export_path;
    const std::string ext = file_extension(path);
    if (ext == ".npy") {
        export_npy(motions, params);
    } else if (ext == ".glb" || ext == ".gltf") {
        const GltfExportReport r = export_gltf(path, motions, GltfExportOptions{params.exact, params.fps_out});
        print_fk_summary(path, motions.size(), r.per_motion, params.exact);
    } else {
        const BvhExportReport r = export_bvh(path, motions, BvhExportOptions{params.fps_out, params.exact});
        for (size_t i = 0; i < r.files.size(); ++i) print_fk_summary(r.files[i], 1, {r.per_motion[i]}, params.exact);
    }
}

}  // namespace tv
