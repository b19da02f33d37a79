// export_file.cpp: see export_file.h.
#include "motion/export_file.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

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

NpyArray npy_array(const std::string& path, const std::vector<Motion>& motions, bool features) {
    check_finite_and_nonempty(motions);
    std::vector<NpyArray> arrays;
    for (const Motion& m : motions)
        arrays.push_back(features ? features_to_npy(motion_to_features(to_temos_rate(m))) : motion_to_npy(to_kit_rate(m)));
    return stack(arrays, motions, path, features ? "64" : "21,3", features ? kTemosFps : kKitFps);
}

}  // namespace

void check_export_file_request(const std::string& path, const ExportFileOptions& options) {
    const std::string ext = file_extension(path);
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) check_output_path(path);  // "is a directory", not "no extension"
    if (ext != ".npy" && ext != ".glb" && ext != ".gltf" && ext != ".bvh")
        throw InputError("--export " + path + ": unknown extension '" + ext + "' (use .npy, .glb, .gltf or .bvh)");
    if (options.features && ext != ".npy") throw InputError("--features: only with an .npy export (got '" + ext + "')");
    if (options.exact && ext == ".npy")
        throw InputError("--exact: only with a .glb/.gltf/.bvh export (NPY holds the positions themselves)");
    if (options.fps_out > 0 && ext == ".npy")
        throw InputError("--fps-out: not with .npy (joints are written at 100 fps like the official scripts, features at 12.5 fps)");
    check_output_path(path);
    if (ext == ".gltf") check_output_path(gltf_bin_path(path));
}

ExportFileReport export_motions_to_file(const std::string& path, const std::vector<Motion>& motions,
                                        const ExportFileOptions& options) {
    check_export_file_request(path, options);
    const std::string ext = file_extension(path);
    ExportFileReport report;
    if (ext == ".npy") {
        const NpyArray out = npy_array(path, motions, options.features);
        write_npy_file(path, out, options.features ? NpyDtype::kFloat32 : NpyDtype::kFloat64);
        report.files = {path};
        report.npy_shape = out.shape;
    } else if (ext == ".glb" || ext == ".gltf") {
        const GltfExportReport r = export_gltf(path, motions, GltfExportOptions{options.exact, options.fps_out});
        report.files = r.files;
        report.per_motion = r.per_motion;
    } else {
        const BvhExportReport r = export_bvh(path, motions, BvhExportOptions{options.fps_out, options.exact});
        report.files = r.files;
        report.per_motion = r.per_motion;
    }
    return report;
}

}  // namespace tv
