// temos_bench.cpp: random official-size bundles, GEMM peak and FLOP counts for the benchmark.
#include "model/temos_bench.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>

#include <torch/torch.h>

#include "model/bundle.h"
#include "model/safetensors.h"
#include "model/temos_net.h"
#include "model/temos_net_torch.h"
#include "motion/error.h"
#include "motion/features.h"
#include "motion/file_io.h"

namespace tv {

std::string write_random_temos_bundle(const std::string& dir, const std::string& vocab_path, uint64_t seed) {
    torch::manual_seed(seed);
    torch::NoGradGuard no_grad;
    TemosArch arch;
    net::TemosNet net(arch);
    SafeTensorsWriter w;
    for (const auto& p : net->named_parameters()) {
        auto t = p.value().detach().contiguous();
        w.add_f32(p.key(), t.sizes().vec(), t.data_ptr<float>());
    }
    BundleConfig c;
    c.text_encoder.files = {{"vocab", "vocab.txt"}};
    const auto& stats = official_kit_stats();
    c.features.mean.assign(stats.mean.begin(), stats.mean.end());
    c.features.std.assign(stats.std.begin(), stats.std.end());
    c.provenance = "random weights (official kit-mmm-xyz architecture, seed " + std::to_string(seed) + "; benchmark)";
    write_bundle(dir, c, w);

    std::string vocab;
    if (!vocab_path.empty()) {
        std::ifstream in(vocab_path, std::ios::binary);
        if (!in) throw InputError(vocab_path + ": cannot read the vocabulary");
        std::ostringstream s;
        s << in.rdbuf();
        vocab = s.str();
    } else {
        // [PAD]=0, [UNK]=100, [CLS]=101, [SEP]=102 as in BERT; the benchmark's words; fillers.
        std::vector<std::string> tokens(30522);
        for (int i = 0; i < 30522; ++i) tokens[i] = "[unused" + std::to_string(i) + "]";
        tokens[0] = "[PAD]";
        tokens[100] = "[UNK]";
        tokens[101] = "[CLS]";
        tokens[102] = "[SEP]";
        const char* words[] = {"a", "person", "walks", "forward", "jumps", "up", "and", "down", "the", "man",
                               "someone", "runs", "turns", "left", "right", "waves", "hand", ".", ",", "##s"};
        int id = 1000;
        for (const char* word : words) tokens[id++] = word;
        for (const auto& t : tokens) vocab += t + "\n";
    }
    write_file_atomically(dir + "/vocab.txt", vocab);
    return dir;
}

namespace {
double gemm_gflops(int threads, int n, torch::ScalarType dtype) {
    const int saved = at::get_num_threads();
    at::set_num_threads(threads);
    c10::InferenceMode guard;
    auto a = torch::randn({n, n}).to(dtype), b = torch::randn({n, n}).to(dtype);
    auto c = torch::mm(a, b);  // warm-up
    double best = 1e30;
    for (int r = 0; r < 3; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        c = torch::mm(a, b);
        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    at::set_num_threads(saved);
    return 2.0 * n * n * static_cast<double>(n) / best / 1e9;
}
}  // namespace

double measure_sgemm_gflops(int threads, int n) { return gemm_gflops(threads, n, torch::kFloat32); }
double measure_bf16_gemm_gflops(int threads, int n) { return gemm_gflops(threads, n, torch::kBFloat16); }

double temos_text_flops(int tokens) {
    const double L = tokens, d = 768, ff = 3072, S = tokens + 2, D = 256, F = 1024;
    const double bert = 6 * (2 * L * (4 * d * d + 2 * d * ff) + 4 * L * L * d);
    const double head = 2 * L * d * D + 6 * (2 * S * (4 * D * D + 2 * D * F) + 4 * S * S * D);
    return bert + head;
}

double temos_decoder_flops(int samples, int frames) {
    const double N = samples, T = frames, D = 256, F = 1024;
    const double self_attn = 2 * T * 4 * D * D + 4 * T * T * D;
    const double cross = 2 * T * 2 * D * D + 2 * 2 * D * D;  // q and out projections per frame, k/v of z
    const double ff = 2 * T * 2 * D * F;
    return N * (6 * (self_attn + cross + ff) + 2 * T * D * 64);
}

}  // namespace tv
