// sample_set.cpp: see sample_set.h.
#include "app/state/sample_set.h"

#include <algorithm>
#include <array>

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

glm::vec3 sample_palette_colour(int k) {
    // Tableau-like hues, darkened a little so the renderer's shading keeps them distinct on the
    // light grey floor; the first entries differ most, as most sessions show 1..5 samples.
    static const std::array<glm::vec3, 12> kPalette = {{
        {0.12f, 0.47f, 0.71f}, {1.00f, 0.50f, 0.05f}, {0.17f, 0.63f, 0.17f}, {0.84f, 0.15f, 0.16f},
        {0.58f, 0.40f, 0.74f}, {0.55f, 0.34f, 0.29f}, {0.89f, 0.47f, 0.76f}, {0.50f, 0.50f, 0.50f},
        {0.74f, 0.74f, 0.13f}, {0.09f, 0.75f, 0.81f}, {0.35f, 0.20f, 0.55f}, {0.00f, 0.45f, 0.35f},
    }};
    return kPalette[static_cast<size_t>(((k % 12) + 12) % 12)];
}

void SampleSet::replace(SampleOrigin origin, std::vector<Motion> motions, std::vector<std::vector<float>> latents,
                        std::vector<long long> seeds) {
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
    recolour();
}

int SampleSet::add(SampleOrigin origin, Motion motion, std::vector<float> latent, long long seed) {
    Sample s;
    s.motion = std::move(motion);
    s.latent = std::move(latent);
    s.origin = origin;
    s.seed = seed;
    s.id = next_id_++;
    samples_.push_back(std::move(s));
    recolour();
    return size() - 1;
}

void SampleSet::remove(int index) {
    if (index < 0 || index >= size()) return;
    samples_.erase(samples_.begin() + index);
    recolour();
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
    if (index < 0 || index >= size()) return;
    const std::vector<int> vis = visible_indices();
    const bool already_solo = vis.size() == 1 && vis[0] == index;
    for (int i = 0; i < size(); ++i) samples_[static_cast<size_t>(i)].visible = already_solo || i == index;
}

void SampleSet::recolour() {
    // Colour follows list position, so sample 1 is always the same blue whatever came before it.
    for (int i = 0; i < size(); ++i) samples_[static_cast<size_t>(i)].colour = sample_palette_colour(i);
}

}  // namespace tv
