// train.cpp: the TEMOS training loop in LibTorch (see train.h for the recipe).
#include "train/train.h"

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "model/bundle.h"
#include "model/glove.h"
#include "model/glove_backbone.h"
#include "model/safetensors.h"
#include "model/temos_net_torch.h"
#include "train/dataset.h"
#include "train/sentences.h"
#include "train/communicator.h"
#include "train/train_torch.h"
#include "motion/body_stats.h"
#include "motion/error.h"
#include "motion/file_io.h"

namespace fs = std::filesystem;

namespace tv {
using namespace training;
namespace {

// Ctrl-C (SIGINT) or SIGTERM during training: stop after the current step as when the --max-minutes
// budget runs out, so that the checkpoint and the bundle are written; a second signal ends the
// process at once.
std::atomic<bool> g_stop_requested{false};

extern "C" void request_stop(int sig) {
    if (g_stop_requested.exchange(true)) {
        std::signal(sig, SIG_DFL);
        std::raise(sig);
    }
}

// Installs request_stop for the lifetime of a training loop, then puts the old handlers back.
class StopOnSignal {
public:
    StopOnSignal() : old_int_(std::signal(SIGINT, request_stop)), old_term_(std::signal(SIGTERM, request_stop)) {
        g_stop_requested = false;
    }
    ~StopOnSignal() {
        std::signal(SIGINT, old_int_);
        std::signal(SIGTERM, old_term_);
    }
    StopOnSignal(const StopOnSignal&) = delete;
    StopOnSignal& operator=(const StopOnSignal&) = delete;

private:
    void (*old_int_)(int);
    void (*old_term_)(int);
};

using Clock = std::chrono::steady_clock;
using Logger = std::function<void(const std::string&)>;

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The learning rate of step `step` (0-based) under the warm-up and cosine options (train.h).
double learning_rate_at(const TrainOptions& o, long long step, int batches_per_epoch) {
    double lr = o.lr;
    if (o.lr_decay_epochs > 0) {
        const double progress =
            std::min(1.0, static_cast<double>(step) / (static_cast<double>(o.lr_decay_epochs) * batches_per_epoch));
        lr = o.lr_min + (o.lr - o.lr_min) * 0.5 * (1.0 + std::cos(M_PI * progress));
    }
    if (o.warmup_steps > 0 && step < o.warmup_steps) lr *= static_cast<double>(step + 1) / o.warmup_steps;
    return lr;
}

void set_learning_rate(torch::optim::AdamW& optimizer, double lr) {
    for (auto& group : optimizer.param_groups()) static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
}

// Every rank publishes its fields; each compares them with rank 0's (rank 0 with everyone's), and
// a difference is an InputError naming the option and both values.
void check_ranks_agree(Communicator& comm, const nlohmann::json& mine) {
    if (comm.world_size() == 1) return;
    comm.publish("options/" + std::to_string(comm.rank()), mine.dump());
    const auto compare = [&](int other) {
        const auto theirs = nlohmann::json::parse(comm.fetch("options/" + std::to_string(other)));
        for (const auto& [flag, value] : mine.items())
            if (!theirs.contains(flag) || theirs.at(flag) != value)
                throw InputError(flag + ": rank " + std::to_string(other) + " has " +
                                 (theirs.contains(flag) ? theirs.at(flag).dump() : std::string("nothing")) + ", rank " +
                                 std::to_string(comm.rank()) + " has " + value.dump() +
                                 " (every rank must be started with the same training options and data)");
    };
    if (comm.is_writer())
        for (int r = 1; r < comm.world_size(); ++r) compare(r);
    else
        compare(0);
}

// Runs `load` on rank 0 only and tells the other ranks how it went, under `key`: an InputError
// there (a missing checkpoint, say) stops every rank with rank 0's message, instead of leaving the
// others waiting for weights that never come.
void on_writer(Communicator& comm, const std::string& key, const std::function<void()>& load) {
    if (comm.is_writer()) {
        try {
            load();
        } catch (const InputError& e) {
            comm.publish(key, std::string("error\n") + e.what());
            throw;
        }
        comm.publish(key, "ok\n");
    } else {
        const std::string status = comm.fetch(key);
        if (status.rfind("error\n", 0) == 0) throw InputError("rank 0: " + status.substr(6));
    }
}

// The samples of one global batch: every rank draws every clip's choices (mirror, sentence, word
// dropout, window) from the same generator, so the data order does not depend on the world size.
std::vector<Sample> global_batch_samples(const std::vector<int>& clips, const TrainingData& d, const TrainOptions& o,
                                         std::mt19937_64& rng) {
    const WarpTime warp = o.phase_warp ? warp_time(o.arch) : WarpTime{};
    std::vector<Sample> samples;
    for (int i : clips) {
        const DatasetClip& c = d.ds.clips[i];
        const bool mirror = std::uniform_real_distribution<double>(0.0, 1.0)(rng) < o.mirror_probability;
        const std::string content = mirror ? mirror_content(c.content) : c.content;
        const std::vector<int> ids = encode_ids(d.table, random_sentence(content, c.style, PhrasingSet::kTrain, rng));
        samples.push_back(make_sample(mirror ? &c.mirrored : &c.features, drop_words(ids, o.word_dropout, rng),
                                      o.crop_frames, rng, mirror ? d.cycle_starts_mirrored[i] : d.cycle_starts[i],
                                      warp));
    }
    return samples;
}

// Fixed, mirrored-or-not choice and sentence per validation clip, so val losses are comparable.
std::vector<Sample> validation_samples(const TrainingData& d, const TrainOptions& o) {
    std::vector<Sample> out;
    std::mt19937_64 vrng(o.seed ^ 0x5eedULL);
    for (int i : d.val_clips) {
        const DatasetClip& c = d.ds.clips[i];
        const bool mirror = (vrng() & 1) != 0;
        const std::string content = mirror ? mirror_content(c.content) : c.content;
        out.push_back(make_sample(mirror ? &c.mirrored : &c.features,
                                  encode_ids(d.table, random_sentence(content, c.style, PhrasingSet::kTrain, vrng)), 0,
                                  vrng));
    }
    return out;
}

// The latent noise of a training step: the same for every rank and world size.
uint64_t step_noise_seed(uint64_t seed, long long step) { return seed * 2654435761ULL + static_cast<uint64_t>(step); }

// Sums of a step's or a validation pass's loss terms, in the order all_reduce_sum carries them.
struct LossSums {
    double total = 0, rec_text = 0, rec_motion = 0, kl = 0, latent = 0, velocity = 0, tempo = 0, trajectory = 0;
    void add(const Losses& l, double weight) {
        total += weight * l.total.item<double>();
        rec_text += weight * l.rec_text.item<double>();
        rec_motion += weight * l.rec_motion.item<double>();
        kl += weight * l.kl.item<double>();
        latent += weight * l.latent.item<double>();
        velocity += weight * l.velocity.item<double>();
        tempo += weight * l.tempo.item<double>();
        trajectory += weight * l.trajectory.item<double>();
    }
};

// The validation pass: the global batches of the validation clips, sharded like training batches;
// losses and limb speeds summed over the ranks. Fills the val_* fields of `rec`.
void validate(net::TemosNet& model, const std::vector<Sample>& val, const TrainingData& d, const TrainOptions& o,
              Communicator& comm, EpochRecord& rec) {
    model->eval();
    torch::NoGradGuard no_grad;
    const size_t global_batch = static_cast<size_t>(o.batch) * comm.world_size();
    LossSums sums;
    LimbSpeedSums limbs;
    for (size_t i = 0; i < val.size(); i += global_batch) {
        const std::vector<Sample> part(val.begin() + static_cast<long>(i),
                                       val.begin() + static_cast<long>(std::min(val.size(), i + global_batch)));
        const Shard shard = make_shard(part, comm.rank(), comm.world_size(), d.ds.stats, d.table_tensor, o.arch.latent,
                                       o.seed + 77 + i);
        if (shard.rows.empty()) continue;
        const Losses losses = compute_losses(*model, shard, o, d.loss_constants);
        sums.add(losses, static_cast<double>(part.size()));
        const LimbSpeedSums l = validation_limb_speeds(*model, shard, losses, part, d.ds.stats);
        limbs.real += l.real;
        limbs.motion_path += l.motion_path;
        limbs.text_path += l.text_path;
    }
    auto totals = torch::tensor({sums.total, sums.rec_text, sums.rec_motion, limbs.real, limbs.motion_path,
                                 limbs.text_path, sums.trajectory}, torch::kFloat64);
    comm.all_reduce_sum({totals}, "the validation all-reduce");
    const auto t = totals.accessor<double, 1>();
    const double n = static_cast<double>(val.size());
    rec.val_loss = t[0] / n;
    rec.val_rec_text = t[1] / n;
    rec.val_rec_motion = t[2] / n;
    rec.val_limb_motion = t[3] > 0 ? t[4] / t[3] : 0.0;
    rec.val_limb_text = t[3] > 0 ? t[5] / t[3] : 0.0;
    rec.val_trajectory = t[6] / n;
}

std::string world_label(int world) { return world == 1 ? "1 rank" : std::to_string(world) + " ranks"; }

}  // namespace

namespace training {

std::string format_duration(double s) {
    if (!std::isfinite(s) || s < 0) return "--:--";
    const long long t = static_cast<long long>(s + 0.5);
    char buf[32];
    if (t >= 3600)
        std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", t / 3600, (t / 60) % 60, t % 60);
    else
        std::snprintf(buf, sizeof buf, "%02lld:%02lld", t / 60, t % 60);
    return buf;
}

// LibTorch takes every activation, gradient and dropout mask from malloc and frees it within the
// step. glibc serves such multi-megabyte blocks with mmap (or trims the heap top after the free),
// so every step faults the same pages back in: measured 19k extra page faults per step at
// --layers 2 --latent 128 --ff 512, which made the step 0.59 s against 0.35 s in PyTorch eager
// (whose allocation history happens to raise glibc's adaptive thresholds). The sizes repeat every
// step, so training keeps freed blocks in the heap for reuse: blocks up to 32 MB (the largest
// threshold glibc accepts) come from the heap, and the heap is trimmed only past 1 GB free.
void keep_freed_blocks_for_reuse() {
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

TemosArch make_arch(const TrainOptions& o) {
    TemosArch a;
    a.latent_dim = o.arch.latent;
    a.ff_size = o.arch.ff;
    a.num_layers = o.arch.layers;
    a.num_heads = o.arch.heads;
    a.decoder_query_film = o.arch.query_film;
    a.decoder_query_tempo = o.arch.query_tempo;
    a.decoder_tempo_range = o.arch.tempo_range;
    a.dropout = o.dropout;
    a.text_kind = "glove";
    a.text_width = kGloveDim;
    return a;
}

}  // namespace training

void apply_quick_settings(TrainOptions& o, bool max_minutes_given) {
    o.arch.layers = 1;
    o.arch.latent = 64;
    o.arch.ff = 128;
    o.arch.heads = 4;
    o.vocab_rank = 5000;
    if (!max_minutes_given) o.max_minutes = 3.0;
}

namespace {

// train_temos on one rank (the wrapper below adds what a user needs after a lost rank).
TrainResult train_rank(const TrainOptions& opts, const Logger& log_fn) {
    TrainOptions o = opts;
    check_options(o);
    const auto t_start = Clock::now();
    // The rendezvous comes first: a wrong address or a port in use is reported before minutes of
    // data loading. Only rank 0 logs.
    Communicator comm(o.distributed);
    const Logger log = [&](const std::string& s) {
        if (log_fn && comm.is_writer()) log_fn(s);
    };
    const int world = comm.world_size();
    const int global_batch = o.batch * world;
    torch::set_num_threads(o.threads);
    torch::manual_seed(o.seed);
    if (world > 1)
        log("distributed: " + world_label(world) + " (rendezvous " + o.distributed.master_addr + ":" +
            std::to_string(o.distributed.master_port) + "), global batch " + std::to_string(global_batch) + " = " +
            std::to_string(o.batch) + " per rank");

    const TrainingData d = load_training_data(o, log);
    // Only now: loading leaves hundreds of MB of freed parse buffers, which go back to the system
    // instead of scattering the steps' blocks over a fragmented heap.
    malloc_trim(0);
    keep_freed_blocks_for_reuse();
    check_ranks_agree(comm, agreement_fields(o, d));

    // Model and optimiser; rank 0 loads --init or --resume, and its weights go to every rank.
    net::register_glove_backbone();
    const TemosArch arch = make_arch(o);
    net::TemosNet model(arch);
    net::set_glove_table(*model->textencoder->text_model, d.table);
    std::vector<torch::Tensor> params;
    long long n_params = 0;
    for (auto& p : model->parameters(true))
        if (p.requires_grad()) {
            params.push_back(p);
            n_params += p.numel();
        }
    torch::optim::AdamW optimizer(params, torch::optim::AdamWOptions(o.lr).weight_decay(o.weight_decay));
    const std::string ckpt_dir = (fs::path(o.out) / "checkpoint").string();
    CheckpointState start;
    on_writer(comm, "start", [&] {
        if (!o.init_from.empty()) {
            const double text_sigma_scale = init_from_bundle(*model, o);
            log("init: weights from " + o.init_from);
            if (text_sigma_scale != 1.0)
                log("init: its text sigma scale (" + nlohmann::json(text_sigma_scale).dump() +
                    ") is not carried over: the new bundle samples as trained");
        }
        if (o.resume) {
            // The loaded state carries the old learning rate; the options' one (and schedule, set
            // before every step) wins: lets a resumed run anneal, e.g. --lr 1e-4 after 2e-4.
            start = load_checkpoint(ckpt_dir, model, optimizer, o);
            log("resume: from epoch " + std::to_string(start.epoch) + " (" + std::to_string(start.steps) +
                " steps, written by " + world_label(start.world_size) + " with global batch " +
                std::to_string(start.global_batch) + ")");
            comm.publish("resume/optimizer", optimizer_bytes(optimizer));
            comm.publish("resume/state", nlohmann::json{{"epoch", start.epoch}, {"steps", start.steps},
                                                        {"seconds", start.seconds}}.dump());
        }
    });
    if (o.resume && !comm.is_writer()) {
        load_optimizer_bytes(optimizer, comm.fetch("resume/optimizer"));
        const auto s = nlohmann::json::parse(comm.fetch("resume/state"));
        start.epoch = s.at("epoch");
        start.steps = s.at("steps");
        start.seconds = s.at("seconds");
    }
    comm.broadcast_from_writer(model->parameters(true), "the weights broadcast");
    {
        std::ostringstream s;
        s << "model: layers " << o.arch.layers << ", latent " << o.arch.latent << ", ff " << o.arch.ff << ", heads "
          << o.arch.heads << decoder_queries_description(arch) << ", " << n_params
          << " trainable parameters; AdamW lr " << o.lr << " wd " << o.weight_decay
          << ", batch " << global_batch << (world > 1 ? " (" + world_label(world) + ")" : std::string()) << ", "
          << o.threads << " thread(s)" << (world > 1 ? " per rank" : "");
        if (o.limb_weight != 1.0) s << "; wrists' and ankles' reconstruction weighted x" << o.limb_weight;
        if (o.text_samples > 1) s << "; text path trained on the best of " << o.text_samples << " samples";
        if (o.trajectory_weight > 0) {
            s << "; root path loss weighted x" << o.trajectory_weight
              << (o.trajectory_motion_only ? " (motion path only)" : "")
              << (o.trajectory_of_means ? " on the latent means' decodes" : "")
              << (o.trajectory_energy ? ", the text path's as the energy score of two samples" : "");
            if (o.trajectory_repulsion != 1.0) s << " (their push apart weighted x" << o.trajectory_repulsion << ")";
        }
        log(s.str());
    }

    const StopOnSignal stop_on_signal;
    const bool tty = isatty(2);
    const double budget = o.max_minutes > 0 ? o.max_minutes * 60.0 : 1e300;
    std::mt19937_64 size_rng(0);  // any generator: the oversampled length does not depend on it
    const size_t epoch_clips = epoch_clip_list(d, o, size_rng).size();
    const int batches_per_epoch = static_cast<int>((epoch_clips + global_batch - 1) / global_batch);
    TrainResult result;
    result.parameters = n_params;
    result.world_size = world;
    std::vector<EpochRecord> history = start.history;
    long long steps = start.steps;
    const auto session_start = Clock::now();
    long long session_steps = 0;
    auto last_line = Clock::now();
    auto last_ckpt = Clock::now();
    std::string provenance_base = "trained by temos-viz train on the Bandai Namco Research Motion Dataset (" +
                                  std::to_string(d.train_clips.size()) + " train clips" +
                                  (o.mirror_probability > 0 ? " + mirrors)" : ")");
    if (!o.command_line.empty()) provenance_base += "; command: " + o.command_line;
    const auto training_seconds = [&] { return start.seconds + seconds_since(session_start); };
    const auto save_all = [&](int epoch) {
        if (!comm.is_writer()) return;
        CheckpointState state{epoch, steps, training_seconds(), world, global_batch, history};
        save_checkpoint(ckpt_dir, model, optimizer, state, o);
        std::ostringstream prov;
        prov << provenance_base << "; " << epoch << " epochs, " << steps << " steps, "
             << format_duration(training_seconds()) << " of training"
             << (world > 1 ? " on " + world_label(world) : std::string());
        write_glove_bundle(*model, o, d.ds, d.table, prov.str());
        last_ckpt = Clock::now();
    };
    const std::vector<Sample> val_samples = validation_samples(d, o);

    int last_done_epoch = start.epoch;
    for (int epoch = start.epoch + 1; epoch <= o.epochs && !result.stopped_by_time; ++epoch) {
        model->train();
        std::mt19937_64 rng(o.seed * 1000003ULL + static_cast<uint64_t>(epoch));
        const auto batches = epoch_batches(epoch_clip_list(d, o, rng), d.ds, global_batch, rng);
        LossSums sums;
        int nb = 0;
        for (const auto& clips : batches) {
            const std::vector<Sample> samples = global_batch_samples(clips, d, o, rng);
            const Shard shard = make_shard(samples, comm.rank(), world, d.ds.stats, d.table_tensor, o.arch.latent,
                                           step_noise_seed(o.seed, steps), o.text_samples);
            set_learning_rate(optimizer, learning_rate_at(o, steps, batches_per_epoch));
            optimizer.zero_grad();
            LossSums step;
            if (!shard.rows.empty()) {
                const Losses l = compute_losses(*model, shard, o, d.loss_constants);
                l.total.backward();
                step.add(l, 1.0);
            }
            // Gradients, the step's loss terms and rank 0's stop decision travel in one all-reduce.
            const bool over_budget = comm.is_writer() && (seconds_since(session_start) > budget || g_stop_requested);
            auto scalars = torch::tensor({step.total, step.rec_text, step.rec_motion, step.kl, step.latent,
                                          step.velocity, step.tempo, step.trajectory, over_budget ? 1.0 : 0.0},
                                         torch::kFloat64);
            std::vector<torch::Tensor> reduced;
            for (auto& p : params) {
                if (!p.grad().defined()) p.mutable_grad() = torch::zeros_like(p);
                reduced.push_back(p.grad());
            }
            reduced.push_back(scalars);
            comm.all_reduce_sum(reduced, "the gradient all-reduce");
            optimizer.step();
            ++steps;
            ++session_steps;
            ++nb;
            const auto t = scalars.accessor<double, 1>();
            sums.total += t[0];
            sums.rec_text += t[1];
            sums.rec_motion += t[2];
            sums.kl += t[3];
            sums.latent += t[4];
            sums.velocity += t[5];
            sums.tempo += t[6];
            sums.trajectory += t[7];
            if (t[8] > 0) result.stopped_by_time = true;
            const double el = seconds_since(session_start);
            const double its = session_steps / std::max(el, 1e-9);
            if (tty || std::chrono::duration<double>(Clock::now() - last_line).count() > 30) {
                const long long remaining_steps =
                    static_cast<long long>(o.epochs - epoch) * batches_per_epoch + (batches_per_epoch - nb);
                const double eta = std::min(remaining_steps / std::max(its, 1e-9), budget - el);
                const int width = 20, filled = width * nb / std::max(1, batches_per_epoch);
                char line[512];
                std::snprintf(line, sizeof line,
                              "epoch %d/%d [%s%s] %d/%d  %.2f it/s x %s  ETA %s  loss %.4f (text %.4f motion %.4f kl "
                              "%.3f latent %.4f velocity %.4f tempo %.4f trajectory %.3f m)",
                              epoch, o.epochs, std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                              nb, batches_per_epoch, its, world_label(world).c_str(), format_duration(eta).c_str(),
                              sums.total / nb, sums.rec_text / nb, sums.rec_motion / nb, sums.kl / nb,
                              sums.latent / nb, sums.velocity / nb, sums.tempo / nb, sums.trajectory / nb);
                if (tty && o.progress_bar && comm.is_writer()) {
                    std::fprintf(stderr, "\r%s\x1b[K", line);
                    std::fflush(stderr);
                } else if (std::chrono::duration<double>(Clock::now() - last_line).count() > 30) {
                    log(line);
                }
                last_line = Clock::now();
            }
            if (result.stopped_by_time) break;
        }
        if (nb == 0) break;
        if (tty && o.progress_bar && comm.is_writer()) std::fprintf(stderr, "\n");

        EpochRecord rec;
        rec.epoch = epoch;
        rec.train_loss = sums.total / nb;
        rec.train_rec_text = sums.rec_text / nb;
        rec.train_rec_motion = sums.rec_motion / nb;
        rec.train_kl = sums.kl / nb;
        rec.train_latent = sums.latent / nb;
        if (!val_samples.empty()) {
            validate(model, val_samples, d, o, comm, rec);
            torch::manual_seed(o.seed * 7919ULL + static_cast<uint64_t>(epoch));
        }
        rec.seconds = training_seconds();
        rec.steps = steps;
        rec.lr = learning_rate_at(o, std::max(0LL, steps - 1), batches_per_epoch);
        history.push_back(rec);
        last_done_epoch = epoch;
        char line[600];
        std::snprintf(line, sizeof line,
                      "epoch %d done%s: train loss %.4f (text %.4f motion %.4f kl %.3f latent %.4f velocity %.4f tempo "
                      "%.4f trajectory %.3f m)  val loss %.4f (text %.4f motion %.4f)  val limb speed / real: motion "
                      "path %.2f, text path %.2f  val trajectory %.3f m  lr %.2g  %lld steps, %.2f it/s x %s, %s "
                      "elapsed",
                      epoch, nb < batches_per_epoch ? " (partial)" : "", rec.train_loss, rec.train_rec_text,
                      rec.train_rec_motion, rec.train_kl, rec.train_latent, sums.velocity / nb, sums.tempo / nb,
                      sums.trajectory / nb, rec.val_loss, rec.val_rec_text, rec.val_rec_motion, rec.val_limb_motion,
                      rec.val_limb_text, rec.val_trajectory, rec.lr, steps,
                      session_steps / std::max(seconds_since(session_start), 1e-9), world_label(world).c_str(),
                      format_duration(rec.seconds).c_str());
        log(line);
        if (world > 1) {
            std::snprintf(line, sizeof line, "  all-reduce: %.1f ms per step (waiting for the slowest rank included)",
                          1e3 * comm.reduce_seconds() / std::max(1LL, session_steps));
            log(line);
        }
        if (comm.is_writer() && o.snapshot_every > 0 && epoch % o.snapshot_every == 0) {
            const fs::path dir = fs::path(ckpt_dir) / "snapshots";
            fs::create_directories(dir);
            weights_writer(*model, o.float16_weights)
                .write((dir / ("epoch-" + std::to_string(epoch) + ".safetensors")).string());
        }
        // Checkpoint + bundle every 2 minutes, and always at the end.
        if (std::chrono::duration<double>(Clock::now() - last_ckpt).count() > 120) save_all(epoch);
    }
    if (last_done_epoch > start.epoch || !fs::is_regular_file(fs::path(o.out) / "config.json")) save_all(last_done_epoch);
    if (result.stopped_by_time)
        log(g_stop_requested ? "stopped: interrupted (checkpoint and bundle written; --resume continues)"
                             : "stopped: the --max-minutes budget was reached");
    result.history = history;
    result.seconds = seconds_since(t_start);
    result.steps = steps;
    result.steps_per_second = session_steps / std::max(seconds_since(session_start), 1e-9);
    result.bundle_dir = comm.is_writer() ? o.out : "";
    log("wrote bundle " + o.out + " (" + std::to_string(steps) + " steps, " + format_duration(result.seconds) + ")");
    return result;
}

}  // namespace

TrainResult train_temos(const TrainOptions& opts, const Logger& log_fn) {
    try {
        return train_rank(opts, log_fn);
    } catch (const DistributedError& e) {
        const fs::path state = fs::path(opts.out) / "checkpoint" / "state.json";
        throw DistributedError(std::string(e.what()) + "; " +
                               (fs::is_regular_file(state)
                                    ? "the last checkpoint, " + state.parent_path().string() +
                                          ", is intact: continue with --resume"
                                    : std::string("no checkpoint had been written yet")));
    }
}

}  // namespace tv
