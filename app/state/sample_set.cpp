// sample_set.cpp: see sample_set.h.
#include "app/state/sample_set.h"

#include <algorithm>

namespace tv {

const char* sample_origin_name(SampleOrigin origin) {
    switch (origin) {
        case SampleOrigin::kGenerated: return "sample";
        case SampleOrigin::kInterpolation: return "interp";
        case SampleOrigin::kLatentPoint: return "latent";
        case SampleOrigin::kImported: return "file";
    }
    return "?";
}

void SampleSet::replace(SampleOrigin origin, std::vector<Motion> motions, std::vector<std::vector<float>> latents,
                        std::vector<long long> seeds) {
    ++version_;
    // Replaced samples go where the first old one of that origin was, so the list order (and with it
    // the colours) stays stable while the user iterates on a prompt.
    auto first = std::find_if(samples_.begin(), samples_.end(), [&](const Sample& s) { return s.origin == origin; });
    size_t insert_at = static_cast<size_t>(first - samples_.begin());
    samples_.erase(std::remove_if(samples_.begin(), samples_.end(), [&](const Sample& s) { return s.origin == origin; }),
                   samples_.end());
    insert_at = std::min(insert_at, samples_.size());
    std::vector<Sample> fresh;
    for (size_t i = 0; i < motions.size(); ++i) {
        Sample s;
        s.motion = std::move(motions[i]);
        if (i < latents.size()) s.latent = std::move(latents[i]);
        s.seed = i < seeds.size() ? seeds[i] : s.motion.provenance.seed;
        s.origin = origin;
        s.id = next_id_++;
        fresh.push_back(std::move(s));
    }
    samples_.insert(samples_.begin() + static_cast<std::ptrdiff_t>(insert_at), std::make_move_iterator(fresh.begin()),
                    std::make_move_iterator(fresh.end()));
}

int SampleSet::add(SampleOrigin origin, Motion motion, std::vector<float> latent, long long seed) {
    ++version_;
    Sample s;
    s.motion = std::move(motion);
    s.latent = std::move(latent);
    s.origin = origin;
    s.seed = seed;
    s.id = next_id_++;
    samples_.push_back(std::move(s));
    return size() - 1;
}

void SampleSet::remove(int index) {
    ++version_;
    if (index < 0 || index >= size()) return;
    samples_.erase(samples_.begin() + index);
}

int SampleSet::count(SampleOrigin origin) const {
    return static_cast<int>(std::count_if(samples_.begin(), samples_.end(), [&](const Sample& s) { return s.origin == origin; }));
}

std::vector<int> SampleSet::visible_indices() const {
    std::vector<int> out;
    for (int i = 0; i < size(); ++i)
        if (samples_[static_cast<size_t>(i)].visible) out.push_back(i);
    return out;
}

std::vector<int> SampleSet::selected_indices() const {
    std::vector<int> out;
    for (int i = 0; i < size(); ++i)
        if (samples_[static_cast<size_t>(i)].selected) out.push_back(i);
    return out;
}

int SampleSet::max_visible_frames() const {
    int frames = 0;
    for (const Sample& s : samples_)
        if (s.visible) frames = std::max(frames, s.motion.frames());
    return frames;
}

void SampleSet::toggle_solo(int index) {
    ++version_;
    if (index < 0 || index >= size()) return;
    const std::vector<int> vis = visible_indices();
    const bool already_solo = vis.size() == 1 && vis[0] == index;
    for (int i = 0; i < size(); ++i) samples_[static_cast<size_t>(i)].visible = already_solo || i == index;
}

}  // namespace tv
