// motion.h: a motion of the MMM 21-joint skeleton, the value every layer passes around.
//
// Joints are stored in the TEMOS frame (the KIT "fke" frame): Y up, MMM units (millimetres of the
// normalised MMM reference body, standing root height about 540), and a mirror image of the world
// (see display_transform.h for the one place where that is undone for viewing and export).
#pragma once

#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "motion/skeleton.h"

namespace tv {

constexpr float kTemosFps = 12.5f;   // the rate the network runs at
constexpr float kKitFps = 100.0f;    // KIT capture rate, and the release's sampling output

// Where a motion came from; exporters write it into their metadata, the UI shows it.
struct MotionProvenance {
    std::string source;   // file path, or "text" / "interpolation" / "latent"
    std::string text;     // prompt, when generated
    long long seed = -1;  // sampling seed, -1 when not sampled
    float fact = 1.0f;    // sigma multiplier used
    int sample_index = -1;
    // Imported files: the source's own rate and length before resampling to 12.5 fps (0: unknown),
    // so --info can report the source duration as its header states it (source_frames / source_fps).
    double source_fps = 0.0;
    long long source_frames = 0;
    // Planted feet locked by tv::clean_feet (motion/foot_cleanup.h); exports record it.
    bool feet_cleaned = false;
};

struct Motion {
    float fps = kTemosFps;
    std::vector<glm::vec3> joints;  // frames x 21, row-major by frame
    std::string label;              // short name for legends and file names
    MotionProvenance provenance;

    int frames() const { return static_cast<int>(joints.size() / kNumJoints); }
    float duration_seconds() const { return frames() > 0 ? (frames() - 1) / fps : 0.0f; }
    glm::vec3& at(int frame, int joint) { return joints[static_cast<size_t>(frame) * kNumJoints + joint]; }
    const glm::vec3& at(int frame, int joint) const {
        return joints[static_cast<size_t>(frame) * kNumJoints + joint];
    }
};

// Allocates `frames` frames of zeros at `fps`.
Motion make_motion(int frames, float fps);

}  // namespace tv
