// step_benchmark.cpp: `temos-viz train --bench` and `--bench-scaling`: seconds per training step
// (and the all-reduce's share) on random data of the requested sizes, through the same losses,
// shards and all-reduce as training (train/train.h: benchmark_train_step).
#include <chrono>
#include <random>

#include <torch/torch.h>

#include "model/glove_backbone.h"
#include "model/temos_net_torch.h"
#include "train/communicator.h"
#include "train/train.h"
#include "train/train_torch.h"

namespace tv {

using namespace training;

StepBenchmarkResult benchmark_train_step(const StepBenchmark& c) {
    Communicator comm(c.distributed);
    keep_freed_blocks_for_reuse();
    torch::set_num_threads(c.threads);
    torch::manual_seed(0);
    net::register_glove_backbone();
    TrainOptions o;
    o.arch = c.arch;
    net::TemosNet model(make_arch(o));
    comm.broadcast_from_writer(model->parameters(true), "the weights broadcast");
    model->train();
    std::vector<torch::Tensor> params;
    for (auto& p : model->parameters(true))
        if (p.requires_grad()) params.push_back(p);
    torch::optim::AdamW optimizer(params, torch::optim::AdamWOptions(o.lr).weight_decay(o.weight_decay));
    // A global batch of c.batch clips, this rank's share of it as in training.
    std::vector<Sample> global;
    std::vector<Features> features(static_cast<size_t>(c.batch), make_features(c.frames));
    std::mt19937_64 rng(0);
    std::normal_distribution<float> normal;
    for (auto& f : features)
        for (float& v : f.values) v = normal(rng);
    FeatureStats stats;
    stats.mean.fill(0.0f);
    stats.std.fill(1.0f);
    const torch::Tensor table = torch::randn({64, kGloveDim});
    for (auto& f : features) {
        std::vector<int> ids(static_cast<size_t>(c.words));
        for (int& id : ids) id = static_cast<int>(rng() % 64);
        global.push_back(Sample{&f, ids, 0, c.frames, 0.0, {}});
    }
    StepBenchmarkResult r;
    r.world_size = comm.world_size();
    double reduce_seconds0 = 0, reduce_bytes0 = 0;
    for (int i = 0; i < c.warmup + c.steps; ++i) {
        if (i == c.warmup) {
            reduce_seconds0 = comm.reduce_seconds();
            reduce_bytes0 = comm.reduced_bytes();
        }
        const auto t0 = std::chrono::steady_clock::now();
        const Shard shard = make_shard(global, comm.rank(), comm.world_size(), stats, table, o.arch.latent, i);
        const Losses l = compute_losses(*model, shard, o, {});
        optimizer.zero_grad();
        l.total.backward();
        std::vector<torch::Tensor> grads;
        for (auto& p : params) grads.push_back(p.grad());
        comm.all_reduce_sum(grads, "the gradient all-reduce");
        optimizer.step();
        if (i >= c.warmup) r.seconds_per_step += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / c.steps;
    }
    r.all_reduce_seconds_per_step = (comm.reduce_seconds() - reduce_seconds0) / c.steps;
    r.all_reduce_bytes_per_step = (comm.reduced_bytes() - reduce_bytes0) / c.steps;
    return r;
}

}  // namespace tv
