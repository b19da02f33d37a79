// skinny_linear.h: y = x W^T + b for a few rows of x (a prompt's 5-20 tokens, up to 64), at the
// memory speed of the weights.
//
// Encoding one prompt with DistilBERT multiplies ~8 token rows by 42 M fp32 weights (170 MB): the
// work is reading the weights once. A BLAS sgemm packs W for every call and reaches about 5 GB/s
// on this project's 2-core machines (measured with 8 rows: 768x768 0.44 ms, 3072x768 1.9 ms); this
// keeps W packed once, as 16-column panels [out/16][in][16], and streams each panel past all rows
// with AVX-512 (two panels at a time, so one broadcast of x feeds two FMAs): 12-13 GB/s, 2.4-2.6x.
// Each output is summed over the inputs in order, so results differ from BLAS only by rounding
// (~1e-6 relative). Torch-free; model/packed_encoder_layer.h builds on it.
#pragma once

#include <functional>
#include <vector>

namespace tv {

// Runs body(begin, end) over parts of [0, n), possibly on several threads (the caller's thread
// pool, e.g. LibTorch's); empty: body(0, n) on the calling thread.
using ParallelFor = std::function<void(int n, const std::function<void(int begin, int end)>& body)>;

class SkinnyLinear {
public:
    // Rows this is for; more rows go to BLAS, which then uses the caches well. Measured on the
    // official sizes (768x3072, 3072x768, 2304x768): 2.2-3.3x torch::linear at 8-16 rows, 1.3-1.6x
    // at 24-40, 1.05-1.1x at 64, 0.9x at 128 (each 32-column panel pair stays in the cache while
    // the rows stream past it in groups of 8).
    static constexpr int kMaxRows = 64;

    // Whether this CPU and the shape allow it (AVX-512F, `out` a multiple of 32).
    static bool usable(int out);

    // `weight` row-major [out, in] (torch's Linear layout), `bias` [out] or null.
    SkinnyLinear(const float* weight, const float* bias, int out, int in);

    // y[rows, out] = x[rows, in] W^T + b; rows <= kMaxRows; x and y row-major and contiguous.
    // `parallel` splits the output columns (32 at a time) between threads.
    void apply(const float* x, int rows, float* y, const ParallelFor& parallel = {}) const;

private:
    int out_, in_;
    std::vector<float> panels_;  // [out/16][in][16]
    std::vector<float> bias_;    // [out], zeros without a bias
};

}  // namespace tv
