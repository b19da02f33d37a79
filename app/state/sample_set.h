// sample_set.h: the motions on screen and what the user chose about each one (visibility,
// selection for export; sample i is drawn in the renderer's palette_color(i)), independent of how they are drawn.
//
// Generated samples of the current prompt, the interpolation result (a single pose or a strip of K),
// points decoded from the latent map and imported files live in one list, so the viewport, timeline,
// sample table and export all agree on "the samples". A new generation replaces the previous
// generated samples but keeps imported motions, which the user loaded on purpose.
#pragma once

#include <string>
#include <vector>

#include "motion/motion.h"

namespace tv {

enum class SampleOrigin { kGenerated, kInterpolation, kLatentPoint, kImported };

const char* sample_origin_name(SampleOrigin origin);

struct Sample {
    Motion motion;
    std::vector<float> latent;  // the z that was decoded (empty for imported files not yet encoded)
    SampleOrigin origin = SampleOrigin::kGenerated;
    bool visible = true;
    bool selected = true;  // export and snapshot take the selected samples
    long long seed = -1;   // -1: not sampled (mean latent, imported)
    int id = 0;            // stable over edits of the list, for UI widget ids
};

class SampleSet {
public:
    // Replaces every sample of `origin` with `motions` (and their latents, when given: one per motion
    // or none), keeping the others; visibility of replaced samples is reset to visible.
    void replace(SampleOrigin origin, std::vector<Motion> motions, std::vector<std::vector<float>> latents = {},
                 std::vector<long long> seeds = {});
    // Appends one sample; returns its index.
    int add(SampleOrigin origin, Motion motion, std::vector<float> latent = {}, long long seed = -1);
    void remove(int index);
    void clear() {
        samples_.clear();
        ++version_;
    }
    // Bumped by every change of the list or of a sample's motion or visibility, so the viewport
    // knows when to rebuild its scene. Edits through operator[] must call touch().
    int version() const { return version_; }
    void touch() { ++version_; }

    int size() const { return static_cast<int>(samples_.size()); }
    bool empty() const { return samples_.empty(); }
    Sample& operator[](int i) { return samples_[static_cast<size_t>(i)]; }
    const Sample& operator[](int i) const { return samples_[static_cast<size_t>(i)]; }
    const std::vector<Sample>& all() const { return samples_; }

    int count(SampleOrigin origin) const;
    // Indices of the visible samples, in list order (what the viewport draws).
    std::vector<int> visible_indices() const;
    // Indices of the selected samples (what export writes); visible or not.
    std::vector<int> selected_indices() const;
    // Frames of the longest visible sample (the timeline length); 0 when nothing is visible.
    int max_visible_frames() const;
    // Shows only sample `index` (solo), or everything again when it is already the only one visible.
    void toggle_solo(int index);

private:
    std::vector<Sample> samples_;
    int next_id_ = 1;
    int version_ = 0;
};

}  // namespace tv
