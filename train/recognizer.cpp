// recognizer.cpp: the 1-D convolutional content classifier of the evaluation (see recognizer.h).
#include "train/recognizer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>

#include <torch/torch.h>

#include "train/sentences.h"

namespace tv {
namespace {

struct ConvNetImpl : torch::nn::Module {
    ConvNetImpl(int64_t classes)
        : c1(register_module("c1", torch::nn::Conv1d(torch::nn::Conv1dOptions(kNumFeatures, 128, 5).padding(2)))),
          c2(register_module("c2", torch::nn::Conv1d(torch::nn::Conv1dOptions(128, 128, 5).padding(2).stride(2)))),
          c3(register_module("c3", torch::nn::Conv1d(torch::nn::Conv1dOptions(128, 128, 5).padding(2).stride(2)))),
          out(register_module("out", torch::nn::Linear(128, classes))) {}

    // x [B, T, 64], valid [B, T] -> logits [B, classes].
    torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& valid) {
        auto h = torch::relu(c1(x.transpose(1, 2)));
        auto m = valid.to(torch::kFloat32).unsqueeze(1);  // [B, 1, T]
        h = h * m;
        h = torch::relu(c2(h));
        m = torch::max_pool1d(m, 5, 2, 2).narrow(2, 0, h.size(2));
        h = h * m;
        h = torch::relu(c3(h));
        m = torch::max_pool1d(m, 5, 2, 2).narrow(2, 0, h.size(2));
        const auto pooled = (h * m).sum(2) / m.sum(2).clamp_min(1.0);
        return out(torch::dropout(pooled, 0.2, is_training()));
    }
    torch::nn::Conv1d c1, c2, c3;
    torch::nn::Linear out;
};
TORCH_MODULE(ConvNet);

std::pair<torch::Tensor, torch::Tensor> pack(const std::vector<const Features*>& seqs, const FeatureStats& stats) {
    const int64_t B = static_cast<int64_t>(seqs.size());
    int64_t T = 1;
    for (const auto* f : seqs) T = std::max<int64_t>(T, f->frames);
    auto x = torch::zeros({B, T, kNumFeatures});
    auto valid = torch::zeros({B, T}, torch::kBool);
    auto xa = x.accessor<float, 3>();
    auto va = valid.accessor<bool, 2>();
    for (int64_t b = 0; b < B; ++b) {
        const Features& f = *seqs[b];
        for (int t = 0; t < f.frames; ++t) {
            va[b][t] = true;
            for (int d = 0; d < kNumFeatures; ++d) {
                float v = (f.at(t, d) - stats.mean[d]) / (stats.std[d] + 1e-12f);
                // dtheta's unwrapped +-2pi spikes (motion/features.h) are meaningless for recognition.
                if (d == kFeatDTheta) v = std::max(-5.0f, std::min(5.0f, v));
                xa[b][t][d] = v;
            }
        }
    }
    return {x, valid};
}

}  // namespace

struct ActionRecognizer::Impl {
    ConvNet net{nullptr};
    FeatureStats stats;
    std::vector<std::string> labels;
    double seconds = 0;
    int threads = 1;
};

ActionRecognizer::ActionRecognizer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ActionRecognizer::ActionRecognizer(ActionRecognizer&&) noexcept = default;
ActionRecognizer& ActionRecognizer::operator=(ActionRecognizer&&) noexcept = default;
ActionRecognizer::~ActionRecognizer() = default;

const std::vector<std::string>& ActionRecognizer::labels() const { return impl_->labels; }
double ActionRecognizer::train_seconds() const { return impl_->seconds; }

int ActionRecognizer::label_index(const std::string& content) const {
    const auto it = std::find(impl_->labels.begin(), impl_->labels.end(), content);
    return it == impl_->labels.end() ? -1 : static_cast<int>(it - impl_->labels.begin());
}

ActionRecognizer ActionRecognizer::train(const MotionDataset& ds, const RecognizerOptions& o,
                                         const std::function<void(const std::string&)>& log) {
    const auto t0 = std::chrono::steady_clock::now();
    auto impl = std::make_unique<Impl>();
    impl->stats = ds.stats;
    impl->labels = ds.contents();
    impl->threads = o.threads;
    torch::set_num_threads(o.threads);
    torch::manual_seed(o.seed);
    impl->net = ConvNet(static_cast<int64_t>(impl->labels.size()));
    ActionRecognizer rec(std::move(impl));

    std::vector<const Features*> seqs;
    std::vector<int64_t> ys;
    for (int i : ds.split_indices(Split::kTrain)) {
        const DatasetClip& c = ds.clips[i];
        seqs.push_back(&c.features);
        ys.push_back(rec.label_index(c.content));
        seqs.push_back(&c.mirrored);
        ys.push_back(rec.label_index(mirror_content(c.content)));
    }
    // Class-balanced loss weights: dataset-1 contents have ~15 clips, dataset-2 ones ~300.
    std::vector<float> counts(rec.impl_->labels.size(), 0.0f);
    for (auto y : ys) counts[y] += 1;
    auto weights = torch::zeros({static_cast<int64_t>(counts.size())});
    for (size_t k = 0; k < counts.size(); ++k)
        weights[k] = counts[k] > 0 ? static_cast<float>(ys.size()) / (counts.size() * counts[k]) : 0.0f;
    weights = weights.clamp_max(10.0f);

    auto& net = rec.impl_->net;
    torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(o.lr));
    std::mt19937_64 rng(o.seed);
    std::vector<size_t> order(seqs.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    net->train();
    for (int epoch = 0; epoch < o.epochs; ++epoch) {
        std::shuffle(order.begin(), order.end(), rng);
        // Length-sorted pools (as in training) keep the padding small.
        const size_t pool = static_cast<size_t>(o.batch) * 8;
        for (size_t p = 0; p < order.size(); p += pool)
            std::sort(order.begin() + static_cast<long>(p), order.begin() + static_cast<long>(std::min(order.size(), p + pool)),
                      [&](size_t a, size_t b) { return seqs[a]->frames < seqs[b]->frames; });
        double loss_sum = 0;
        int nb = 0, correct = 0;
        for (size_t i = 0; i < order.size(); i += o.batch) {
            std::vector<const Features*> part;
            std::vector<int64_t> y;
            for (size_t j = i; j < std::min(order.size(), i + o.batch); ++j) {
                part.push_back(seqs[order[j]]);
                y.push_back(ys[order[j]]);
            }
            auto [x, valid] = pack(part, rec.impl_->stats);
            const auto target = torch::tensor(y, torch::kInt64);
            const auto logits = net->forward(x, valid);
            const auto loss = torch::nn::functional::cross_entropy(
                logits, target, torch::nn::functional::CrossEntropyFuncOptions().weight(weights));
            opt.zero_grad();
            loss.backward();
            opt.step();
            loss_sum += loss.item<double>();
            correct += logits.argmax(1).eq(target).sum().item<int>();
            ++nb;
        }
        if (log && (epoch + 1) % 5 == 0) {
            char line[160];
            std::snprintf(line, sizeof line, "recogniser: epoch %d/%d loss %.4f train accuracy %.3f", epoch + 1, o.epochs,
                          loss_sum / nb, static_cast<double>(correct) / seqs.size());
            log(line);
        }
    }
    net->eval();
    rec.impl_->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return rec;
}

std::vector<int> ActionRecognizer::classify(const std::vector<const Features*>& seqs) const {
    torch::set_num_threads(impl_->threads);
    torch::NoGradGuard no_grad;
    std::vector<int> out;
    out.reserve(seqs.size());
    for (size_t i = 0; i < seqs.size(); i += 64) {
        const std::vector<const Features*> part(seqs.begin() + static_cast<long>(i),
                                                seqs.begin() + static_cast<long>(std::min(seqs.size(), i + 64)));
        auto [x, valid] = pack(part, impl_->stats);
        const auto pred = impl_->net->forward(x, valid).argmax(1);
        for (int64_t b = 0; b < pred.size(0); ++b) out.push_back(static_cast<int>(pred[b].item<int64_t>()));
    }
    return out;
}

}  // namespace tv
