// bench_cli.cpp: `temos-viz --bench [--model DIR]`: inference latency against PyTorch eager.
//
// Times text -> joints (tokenise, encode once, sample, ONE decoder pass, un-normalise, inverse
// features) for 1 and 10 samples at 60 and 200 frames, a K = 10 interpolation between two texts
// (means), and model loading, with 1 and 2 threads; then the same work in PyTorch eager
// (tools/temos_reference.py bench) on the SAME bundle and threads, and prints the ratio. Without
// --model it writes a bundle of the official architecture with random weights (the real
// DistilBERT vocab from $TEMOS_VIZ_DATA when available). Also: the machine's measured GEMM peak
// (torch::mm, float32 and bfloat16) and the achieved GFLOP/s of the reference computation's
// FLOPs, and the bf16 weight variants with their effect on the features.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <thread>

#include <time.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "app/model_commands.h"
#include "model/default_model.h"
#include "model/temos.h"
#include "model/temos_bench.h"
#include "motion/error.h"

namespace tv {
namespace {

const char* kTextA = "a person walks forward";
const char* kTextB = "a person jumps up and down";
constexpr int kRepeats = 10;

struct Timing {
    double median_ms = 0, p95_ms = 0, cpu_median_ms = 0;
};

double process_cpu_ms() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double median(std::vector<double> t) {
    std::sort(t.begin(), t.end());
    return t.size() % 2 ? t[t.size() / 2] : 0.5 * (t[t.size() / 2 - 1] + t[t.size() / 2]);
}

// Wall-clock median and p95, and the median of process CPU time: on a shared machine the CPU
// time of a 1-thread run is the figure least disturbed by other processes.
Timing time_it(const std::function<void()>& fn, int repeats) {
    for (int i = 0; i < 2; ++i) fn();
    std::vector<double> t, cpu;
    for (int i = 0; i < repeats; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = process_cpu_ms();
        fn();
        t.push_back(1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        cpu.push_back(process_cpu_ms() - c0);
    }
    Timing r;
    r.median_ms = median(t);
    r.cpu_median_ms = median(cpu);
    std::sort(t.begin(), t.end());
    r.p95_ms = t[std::min(t.size() - 1, static_cast<size_t>(std::ceil(0.95 * t.size())) - 1)];
    return r;
}

struct Case {
    std::string name;
    int samples, frames;
    bool interpolation;
};

const std::vector<Case> kCases = {{"text_1x60", 1, 60, false},   {"text_10x60", 10, 60, false},
                                  {"text_1x200", 1, 200, false}, {"text_10x200", 10, 200, false},
                                  {"interp_10x60", 10, 60, true}};

std::string capture(const std::string& cmd, int* status) {
    std::string out;
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) {
        *status = -1;
        return out;
    }
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    *status = pclose(p);
    return out;
}

struct Variant {
    const char* name;
    bool bf16_text, bf16_decoder;
};

}  // namespace

int run_bench_inference(const CliParams& params) {
    namespace fs = std::filesystem;
    std::string bundle = params.model_dir;
    std::string temp_dir;
    if (bundle.empty()) {
        temp_dir = (fs::temp_directory_path() / ("temos-viz-bench-" + std::to_string(::getpid()))).string();
        fs::create_directories(temp_dir);
        std::string vocab;
        if (const char* data = std::getenv("TEMOS_VIZ_DATA"); data && *data) {
            const std::string v = std::string(data) + "/fixtures/bert/vocab.txt";
            if (fs::is_regular_file(v)) vocab = v;
        }
        std::printf("writing a random bundle of the official architecture to %s (%s vocabulary)...\n", temp_dir.c_str(),
                    vocab.empty() ? "synthetic" : "DistilBERT");
        std::fflush(stdout);
        bundle = write_random_temos_bundle(temp_dir + "/bundle", vocab);
    }

    std::printf("TEMOS inference benchmark: text -> joints, median / p95 of %d runs\nbundle: %s\n", kRepeats, bundle.c_str());
    if (FILE* f = std::fopen("/proc/loadavg", "r")) {  // other load makes every figure slower
        double l1 = 0;
        if (std::fscanf(f, "%lf", &l1) == 1)
            std::printf("load average %.2f on %u cores%s\n", l1, std::thread::hardware_concurrency(),
                        l1 > 0.5 ? " (the machine is busy: absolute figures are pessimistic, ratios less so)" : "");
        std::fclose(f);
    }
    const double peak1 = measure_sgemm_gflops(1), peak2 = measure_sgemm_gflops(2);
    const double bpeak1 = measure_bf16_gemm_gflops(1), bpeak2 = measure_bf16_gemm_gflops(2);
    std::printf("measured GEMM peak (torch::mm 2048^3): fp32 %.1f GFLOP/s (1 thread), %.1f (2 threads); "
                "bf16 %.1f, %.1f\n\n", peak1, peak2, bpeak1, bpeak2);

    const std::vector<Variant> variants = {{"fp32", false, false}, {"bf16-text", true, false}, {"bf16-all", true, true}};
    // results[variant][threads][case]
    std::map<std::string, std::map<int, std::map<std::string, Timing>>> cpp;
    std::map<std::string, std::map<int, double>> load_s;
    std::map<std::string, std::pair<double, double>> accuracy;  // variant -> (features, joints mm)
    std::vector<std::vector<float>> ref_features;
    std::vector<Motion> ref_motions;
    int tokens_a = 0;

    // PyTorch eager on the same bundle (run between the C++ runs of the same thread count, so both
    // see similar machine load).
    std::map<int, nlohmann::json> py;
    std::string py_note;
    const std::string root = source_tree_root();
    const std::string script = root.empty() ? "" : root + "/tools/temos_reference.py";
    int status = 0;
    if (script.empty() || !fs::is_regular_file(script))
        py_note = "tools/temos_reference.py not found next to the executable's source tree";
    else if (capture("/usr/bin/python3 -c 'import torch' 2>&1", &status), status != 0)
        py_note = "/usr/bin/python3 with torch (python3-torch) is not installed";
    auto run_python = [&](int threads) {
        if (!py_note.empty()) return;
        std::printf("running PyTorch eager (%d thread%s)...\n", threads, threads > 1 ? "s" : "");
        std::fflush(stdout);
        const std::string out = capture("/usr/bin/python3 " + script + " bench --bundle '" + bundle + "' --threads " +
                                            std::to_string(threads) + " --repeats " + std::to_string(kRepeats),
                                        &status);
        try {
            if (status != 0) throw std::runtime_error("exit status " + std::to_string(status));
            const size_t line = out.rfind("\n{");
            py[threads] = nlohmann::json::parse(out.substr(line == std::string::npos ? out.find('{') : line + 1));
        } catch (const std::exception& e) {
            py_note = std::string("the PyTorch run failed (") + e.what() + "): " + out.substr(0, 300);
            py.clear();
        }
    };

    for (int threads : {1, 2}) {
        for (const Variant& v : variants) {
            std::printf("running C++ %s (%d thread%s)...\n", v.name, threads, threads > 1 ? "s" : "");
            std::fflush(stdout);
            TemosParams tp = temos_default_params();
            tp.threads = threads;
            tp.bf16_text_encoder = v.bf16_text;
            tp.bf16_decoder = v.bf16_decoder;
            auto model = Temos::load(bundle, tp);
            load_s[v.name][threads] = model->load_seconds();
            tokens_a = static_cast<int>(model->tokenize(kTextA).ids.size());
            for (const Case& c : kCases) {
                std::function<void()> fn;
                if (c.interpolation) {
                    fn = [&, c] {
                        InterpolationOptions o;
                        o.steps = c.samples;
                        o.frames = c.frames;
                        o.use_mean = true;
                        model->interpolate(LatentEndpoint::from_text(kTextA), LatentEndpoint::from_text(kTextB), o);
                    };
                } else {
                    fn = [&, c] {
                        GenerateOptions o;
                        o.samples = c.samples;
                        o.frames = c.frames;
                        model->generate(kTextA, o);
                    };
                }
                cpp[v.name][threads][c.name] = time_it(fn, kRepeats);
            }
            if (threads == 1) {
                // Effect of the variant on the output: 10 samples, 60 frames, seed 0.
                SampleOptions so;
                so.samples = 10;
                auto z = model->sample_latents(model->encode_text(kTextA).latent, so);
                auto feats = model->decode_features(z, 60);
                auto motions = model->decode(z, 60);
                if (ref_features.empty()) {
                    ref_features = feats;
                    ref_motions = motions;
                }
                double df = 0, dj = 0;
                for (size_t i = 0; i < feats.size(); ++i) {
                    for (size_t k = 0; k < feats[i].size(); ++k)
                        df = std::max(df, double(std::abs(feats[i][k] - ref_features[i][k])));
                    for (size_t k = 0; k < motions[i].joints.size(); ++k)
                        for (int a = 0; a < 3; ++a)
                            dj = std::max(dj, double(std::abs(motions[i].joints[k][a] - ref_motions[i].joints[k][a])));
                }
                accuracy[v.name] = {df, dj};
            }
            if (std::string(v.name) == "fp32") run_python(threads);
        }
    }

    std::printf("\nspeed-up = PyTorch eager / C++ on wall-clock medians; cpu x = the same on process CPU time "
                "(less disturbed by other load); %% peak is of the measured fp32 GEMM peak\n");
    std::printf("%-9s %-12s %3s %19s %19s %8s %7s %8s %7s\n", "variant", "case", "thr", "C++ median/p95 ms",
                "PyTorch median/p95", "speed-up", "cpu x", "GFLOP/s", "% peak");
    for (const Variant& v : variants) {
        for (int threads : {1, 2}) {
            for (const Case& c : kCases) {
                const Timing& t = cpp[v.name][threads][c.name];
                const double flops = (c.interpolation ? 2 : 1) * temos_text_flops(tokens_a) +
                                     temos_decoder_flops(c.samples, c.frames);
                const double gflops = flops / (t.median_ms * 1e-3) / 1e9;
                const double peak = threads == 1 ? peak1 : peak2;
                char pybuf[32] = "-", ratio[16] = "-", cpu_ratio[16] = "-";
                if (py.count(threads)) {
                    const auto& pc = py[threads][c.name];
                    const double pm = pc["median_ms"], pp = pc["p95_ms"];
                    std::snprintf(pybuf, sizeof pybuf, "%8.1f / %-8.1f", pm, pp);
                    std::snprintf(ratio, sizeof ratio, "%.2fx", pm / t.median_ms);
                    if (pc.contains("cpu_median_ms"))
                        std::snprintf(cpu_ratio, sizeof cpu_ratio, "%.2fx", pc["cpu_median_ms"].get<double>() / t.cpu_median_ms);
                }
                char cbuf[32];
                std::snprintf(cbuf, sizeof cbuf, "%8.1f / %-8.1f", t.median_ms, t.p95_ms);
                std::printf("%-9s %-12s %3d %19s %19s %8s %7s %8.1f %6.0f%%\n", v.name, c.name.c_str(), threads, cbuf, pybuf,
                            ratio, cpu_ratio, gflops, 100 * gflops / peak);
            }
        }
    }
    std::printf("\nmodel load (C++): ");
    for (const Variant& v : variants)
        std::printf("%s %.2f s / %.2f s (1 / 2 threads)%s", v.name, load_s[v.name][1], load_s[v.name][2],
                    &v == &variants.back() ? "\n" : "; ");
    for (int threads : {1, 2})
        if (py.count(threads)) std::printf("model load (PyTorch, %d thread%s): %.2f s\n", threads, threads > 1 ? "s" : "",
                                           py[threads]["load_s"].get<double>());
    for (int threads : {1, 2}) {
        const auto& r = cpp["fp32"][threads];
        std::printf("fp32, %d thread%s: 10 samples cost %.2fx one sample at 60 frames, %.2fx at 200 frames\n", threads,
                    threads > 1 ? "s" : "", r.at("text_10x60").median_ms / r.at("text_1x60").median_ms,
                    r.at("text_10x200").median_ms / r.at("text_1x200").median_ms);
    }
    for (const Variant& v : variants)
        if (std::string(v.name) != "fp32")
            std::printf("%s vs fp32 (10 samples x 60 frames): max |features diff| %.3g (normalised units), "
                        "max |joints diff| %.3g mm\n", v.name, accuracy[v.name].first, accuracy[v.name].second);
    if (!py_note.empty()) std::printf("PyTorch eager: skipped: %s\n", py_note.c_str());
    std::printf("GFLOP/s counts the reference computation's FLOPs (full cross-attention, every sample's first "
                "self-attention), so shortcuts show up as higher effective throughput.\n");
    if (!temp_dir.empty()) {
        std::error_code ec;
        fs::remove_all(temp_dir, ec);
    }
    return 0;
}

}  // namespace tv
