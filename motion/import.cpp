// import.cpp: the dispatch of load_motion_file (formats and rates are listed in import.h).
#include "motion/import.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "motion/bvh.h"
#include "motion/error.h"
#include "motion/features.h"
#include "motion/file_io.h"
#include "motion/kit.h"
#include "motion/npy.h"
#include "motion/resample.h"
#include "motion/retarget.h"
#include "motion/smpl.h"

namespace tv {
namespace {

constexpr float kHumanMl3dFps = 20.0f;

std::string shape_text(const std::vector<size_t>& shape) {
    std::string s = "(";
    for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
    return s + (shape.size() == 1 ? ",)" : ")");
}

bool ends_with(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

// Brings a motion at its source rate to 12.5 fps: exact decimation for integer ratios (what the
// release does for 100 Hz), linear resampling otherwise. Records the source's rate and length.
Motion to_temos_rate(Motion motion, double source_fps) {
    motion.provenance.source_fps = source_fps;
    motion.provenance.source_frames = motion.frames();
    const double ratio = source_fps / kTemosFps;
    const double rounded = std::round(ratio);
    if (std::fabs(ratio - rounded) < 1e-6 && rounded >= 1.0) return rounded == 1.0 ? motion : decimate(motion, static_cast<int>(rounded));
    return resample_linear(motion, kTemosFps);
}

// A features array is normalised unless its root heights (dim 0) look like raw units.
bool features_look_normalised(const Features& f) {
    std::vector<float> h;
    h.reserve(static_cast<size_t>(f.frames));
    for (int t = 0; t < f.frames; ++t) h.push_back(std::fabs(f.at(t, kFeatRootHeight)));
    std::nth_element(h.begin(), h.begin() + static_cast<long>(h.size() / 2), h.end());
    return h[h.size() / 2] <= 50.0f;
}

Motion load_npy(const std::string& path, const ImportOptions& options) {
    const NpyArray array = read_npy_file(path);
    const auto& s = array.shape;
    const bool mmm = (s.size() == 3 && s[1] == kNumJoints && s[2] == 3) || (s.size() == 2 && s[1] == kNumJoints * 3);
    if (mmm) {
        const float fps = options.npy_fps > 0.0f ? options.npy_fps : kKitFps;
        return to_temos_rate(motion_from_npy(array, fps, path), fps);
    }
    if (is_smpl_joint_array(array)) {
        const float fps = options.npy_fps > 0.0f ? options.npy_fps : (s[1] == 73 ? kKitFps : kHumanMl3dFps);
        return to_temos_rate(smpl_npy_to_motion(array, fps, path), fps);
    }
    if (s.size() == 2 && s[1] == static_cast<size_t>(kNumFeatures)) {
        Features f = features_from_npy(array, path);
        if (f.frames == 0) throw_input_error(path, 0, "NPY field 'shape': " + shape_text(s) + " has no frames");
        if (features_look_normalised(f)) unnormalise_features(f);
        Motion m = features_to_motion(f, kTemosFps);
        m.provenance.source_fps = kTemosFps;
        m.provenance.source_frames = m.frames();
        return m;
    }
    throw_input_error(path, 0,
                      "NPY field 'shape': " + shape_text(s) +
                          " is not a motion; expected (T, 21, 3) or (T, 63) MMM joints, (T, 22|52|73, 3) SMPL joints "
                          "or (T, 64) TEMOS features");
}

}  // namespace

Motion load_motion_file(const std::string& path) { return load_motion_file(path, ImportOptions{}); }

Motion load_motion_file(const std::string& path, const ImportOptions& options) {
    const std::string ext = file_extension(path);
    Motion motion;
    if (ext == ".bvh") {
        const BvhMotion bvh = read_bvh(path);
        RetargetOptions ro;
        ro.recenter = options.recenter;
        if (!options.mapping_path.empty()) {
            const JointMapping mapping = read_joint_mapping(options.mapping_path);
            motion = retarget_bvh(bvh, mapping, ro);
        } else {
            motion = retarget_bvh(bvh, detect_mapping_or_throw(bvh), ro);
        }
    } else if (ext == ".npy") {
        motion = load_npy(path, options);
    } else if (ends_with(lower(path), "_fke.csv")) {
        motion = to_temos_rate(read_kit_fke_csv(path), kKitFps);
    } else {
        throw_input_error(path, 0,
                          "unsupported motion file '" + (ext.empty() ? std::string("(no extension)") : ext) +
                              "' (expected .bvh, .npy or a KIT *_fke.csv)");
    }
    if (motion.frames() == 0) throw_input_error(path, 0, "the motion has no frames");
    for (const glm::vec3& p : motion.joints)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw_input_error(path, 0, "the motion has non-finite joint positions");
    motion.label = motion_file_label(path);
    motion.provenance.source = path;
    return motion;
}

bool is_motion_file_name(const std::string& path) {
    const std::string ext = file_extension(path);
    return ext == ".bvh" || ext == ".npy" || ends_with(lower(path), "_fke.csv");
}

std::string motion_file_label(const std::string& path) {
    std::string label = std::filesystem::path(path).stem().string();
    if (ends_with(lower(label), "_fke")) label.resize(label.size() - 4);
    return label;
}

}  // namespace tv
