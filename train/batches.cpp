// batches.cpp: samples and padded batches of clips, the epoch's batch order (see train_torch.h).
#include "train/train_torch.h"

#include <algorithm>
#include <cmath>

#include "motion/error.h"

namespace tv::training {

Sample make_sample(const Features* f, std::vector<int> word_ids, int crop_frames, std::mt19937_64& rng,
                   const std::vector<int>& starts, const WarpTime& warp) {
    Sample s{f, std::move(word_ids), 0, f->frames, 0.0, {}};
    std::vector<int> usable;
    for (int t : starts)
        if (t <= f->frames - 10) usable.push_back(t);
    if (!usable.empty()) {
        s.start = usable[std::uniform_int_distribution<size_t>(0, usable.size() - 1)(rng)];
        s.frames = f->frames - s.start;
        if (crop_frames > 0) s.frames = std::min(s.frames, crop_frames);
    } else if (crop_frames > 0 && f->frames > crop_frames) {
        s.start = std::uniform_int_distribution<int>(0, f->frames - crop_frames)(rng);
        s.frames = crop_frames;
    }
    s.cycle_frames = cycle_length_frames(starts);
    if (warp.reference > 0 && !usable.empty())
        s.warped_positions = tempo_warped_positions(starts, s.start, s.frames, warp);
    return s;
}

WarpTime warp_time(const ArchSizes& a) { return {tempo_reference_frames(a.latent), tempo_reach(a.tempo_range)}; }

std::vector<float> tempo_warped_positions(const std::vector<int>& starts, int start, int frames, const WarpTime& warp) {
    return cycle_warped_positions(starts, start, frames, warp.reference, std::exp(-warp.reach), std::exp(warp.reach));
}

Batch make_batch(const std::vector<Sample>& samples, const FeatureStats& stats, const torch::Tensor& table) {
    const int64_t B = static_cast<int64_t>(samples.size());
    int64_t T = 0, L = 1;
    for (const auto& s : samples) {
        T = std::max<int64_t>(T, s.frames);
        L = std::max<int64_t>(L, static_cast<int64_t>(s.word_ids.size()));
    }
    std::vector<float> feats(static_cast<size_t>(B * T * kNumFeatures), 0.0f);
    std::vector<int64_t> lengths(B), ids(static_cast<size_t>(B * L), 0);
    std::vector<uint8_t> wvalid(static_cast<size_t>(B * L), 0);
    std::vector<float> log_cycle(B, 0.0f), has_cycle(B, 0.0f), positions(static_cast<size_t>(B * T), 0.0f);
    std::vector<uint8_t> has_warp(B, 0);
    for (int64_t b = 0; b < B; ++b) {
        const Sample& s = samples[b];
        lengths[b] = s.frames;
        if (!s.warped_positions.empty()) {
            std::copy(s.warped_positions.begin(), s.warped_positions.end(), positions.begin() + b * T);
            has_warp[b] = 1;
        }
        if (s.cycle_frames > 0) {
            log_cycle[b] = static_cast<float>(std::log(s.cycle_frames));
            has_cycle[b] = 1.0f;
        }
        for (int t = 0; t < s.frames; ++t)
            for (int d = 0; d < kNumFeatures; ++d)
                feats[(b * T + t) * kNumFeatures + d] =
                    (s.features->at(s.start + t, d) - stats.mean[d]) / (stats.std[d] + 1e-12f);
        for (size_t w = 0; w < samples[b].word_ids.size(); ++w) {
            ids[b * L + w] = samples[b].word_ids[w];
            wvalid[b * L + w] = 1;
        }
    }
    Batch batch;
    batch.features = torch::from_blob(feats.data(), {B, T, kNumFeatures}, torch::kFloat32).clone();
    batch.log_cycle_frames = torch::tensor(log_cycle);
    batch.has_cycle = torch::tensor(has_cycle);
    if (std::find(has_warp.begin(), has_warp.end(), 1) != has_warp.end()) {
        batch.warped_positions = torch::from_blob(positions.data(), {B, T}, torch::kFloat32).clone();
        batch.has_warp = torch::from_blob(has_warp.data(), {B}, torch::kUInt8).clone().to(torch::kBool);
    }
    batch.valid = net::lengths_to_valid(torch::from_blob(lengths.data(), {B}, torch::kInt64).clone(), T);
    const auto id_tensor = torch::from_blob(ids.data(), {B * L}, torch::kInt64).clone();
    batch.words_valid = torch::from_blob(wvalid.data(), {B, L}, torch::kUInt8).clone().to(torch::kBool);
    batch.words = table.index_select(0, id_tensor).view({B, L, kGloveDim}) *
                  batch.words_valid.unsqueeze(-1).to(torch::kFloat32);
    return batch;
}

Shard make_shard(const std::vector<Sample>& global, int rank, int world, const FeatureStats& stats,
                 const torch::Tensor& table, int latent, uint64_t noise_seed, int text_samples) {
    Shard shard;
    std::vector<Sample> mine;
    int longest = 0;
    for (size_t i = 0; i < global.size(); ++i) {
        longest = std::max(longest, global[i].frames);
        shard.norms.velocity_pairs += std::max(0, global[i].frames - 1);
        if (static_cast<int>(i % static_cast<size_t>(world)) == rank) {
            shard.rows.push_back(static_cast<int>(i));
            mine.push_back(global[i]);
        }
    }
    shard.norms.clips = static_cast<double>(global.size());
    shard.norms.padded_frames = shard.norms.clips * longest;
    if (mine.empty()) return shard;
    shard.batch = make_batch(mine, stats, table);
    auto generator = at::detail::createCPUGenerator(noise_seed);
    const auto n = static_cast<int64_t>(global.size());
    const auto rows = torch::tensor(std::vector<int64_t>(shard.rows.begin(), shard.rows.end()));
    shard.noise_text = torch::randn({n, latent}, generator).index_select(0, rows);
    shard.noise_motion = torch::randn({n, latent}, generator).index_select(0, rows);
    if (text_samples > 1)
        shard.more_noise_text = torch::randn({n, text_samples - 1, latent}, generator).index_select(0, rows);
    return shard;
}

std::vector<std::vector<int>> epoch_batches(const std::vector<int>& clips, const MotionDataset& ds, int batch,
                                            std::mt19937_64& rng) {
    std::vector<int> order = clips;
    std::shuffle(order.begin(), order.end(), rng);
    const size_t pool = static_cast<size_t>(batch) * 8;
    for (size_t p = 0; p < order.size(); p += pool) {
        const auto end = order.begin() + static_cast<long>(std::min(order.size(), p + pool));
        std::stable_sort(order.begin() + static_cast<long>(p), end,
                         [&](int a, int b) { return ds.clips[a].features.frames < ds.clips[b].features.frames; });
    }
    std::vector<std::vector<int>> batches;
    for (size_t i = 0; i < order.size(); i += batch)
        batches.emplace_back(order.begin() + static_cast<long>(i),
                             order.begin() + static_cast<long>(std::min(order.size(), i + batch)));
    std::shuffle(batches.begin(), batches.end(), rng);
    return batches;
}

std::vector<int> encode_ids(const GloveTable& table, const std::string& sentence) {
    return table.encode(sentence).ids;
}

std::vector<int> named_clips(const MotionDataset& ds, const std::vector<std::string>& names) {
    std::vector<int> out;
    for (const auto& n : names) {
        const auto it = std::find_if(ds.clips.begin(), ds.clips.end(), [&](const DatasetClip& c) { return c.name == n; });
        if (it == ds.clips.end()) throw InputError("--only-clips: no clip named '" + n + "' in the data");
        out.push_back(static_cast<int>(it - ds.clips.begin()));
    }
    return out;
}

}  // namespace tv::training
