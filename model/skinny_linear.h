// skinny_linear.h: y = x W^T + b for a few rows of x (a prompt's 5-20 tokens), at the memory speed
// of the weights.
//
// Encoding one prompt with DistilBERT multiplies ~8 token rows by 42 M fp32 weights (170 MB): the
// work is reading the weights once. A BLAS sgemm packs W for every call and reaches about 5 GB/s
// on this project's 2-core machines (measured with 8 rows: 768x768 0.44 ms, 3072x768 1.9 ms); this
// keeps W packed once, as 16-column panels [out/16][in][16], and streams each panel past all rows
// with AVX-512 (two panels at a time, so one broadcast of x feeds two FMAs): 12-13 GB/s, 2.4-2.6x.
// Each output is summed over the inputs in order, so results differ from BLAS only by rounding
// (~1e-6 relative). Torch-free; model/temos_net_torch.cpp uses it for DistilBERT's fp32 linears.
#pragma once

#include <vector>

namespace tv {

class SkinnyLinear {
public:
    // Rows this is for; more rows go to BLAS, which then uses the caches well.
    static constexpr int kMaxRows = 16;

    // Whether this CPU and the shape allow it (AVX-512F, `out` a multiple of 32).
    static bool usable(int out);

    // `weight` row-major [out, in] (torch's Linear layout), `bias` [out] or null.
    SkinnyLinear(const float* weight, const float* bias, int out, int in);

    int out() const { return out_; }
    int in() const { return in_; }
    // y[rows, out] = x[rows, in] W^T + b; rows <= kMaxRows; x and y row-major and contiguous.
    void apply(const float* x, int rows, float* y) const;

private:
    int out_, in_;
    std::vector<float> panels_;  // [out/16][in][16]
    std::vector<float> bias_;    // [out], zeros without a bias
};

}  // namespace tv
