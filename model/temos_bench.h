// temos_bench.h: helpers of the inference benchmark (app/bench_cli.cpp), torch-free header.
//
// The benchmark needs a model of the official architecture even where no official weights exist,
// the machine's measured GEMM peak to state achieved GFLOP/s against, and the FLOP count of the
// work it times. The random bundle is written here (not by the Python reference) so the
// benchmark does not need Python to run its C++ half; the PyTorch-eager half reads the same
// bundle (tools/temos_reference.py bench --bundle DIR), so both time identical weights.
#pragma once

#include <cstdint>
#include <string>

namespace tv {

// Writes a bundle of the official kit-mmm-xyz architecture (DistilBERT base + TEMOS) with random
// weights (torch default initialisation, seeded) into `dir`. `vocab_path`: a 30522-line vocab.txt
// to copy; empty: a synthetic vocabulary of the same size whose first words cover the benchmark's
// prompts (token ids then differ from BERT's, speed does not). Returns the bundle directory.
std::string write_random_temos_bundle(const std::string& dir, const std::string& vocab_path, uint64_t seed = 1234);

// Measured float32 GEMM throughput of torch::mm on n x n matrices with `threads` threads (best
// of a few runs), and the same for bfloat16 inputs (oneDNN; AVX-512 BF16 where available).
double measure_sgemm_gflops(int threads, int n = 2048);
double measure_bf16_gemm_gflops(int threads, int n = 2048);

// Multiply-adds x 2 of the reference (unoptimised) computation: DistilBERT + TEMOS text head on
// `tokens` tokens, and the decoder for `samples` x `frames` (full cross-attention, every layer).
double temos_text_flops(int tokens);
double temos_decoder_flops(int samples, int frames);

}  // namespace tv
