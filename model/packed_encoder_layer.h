// packed_encoder_layer.h: one post-norm transformer encoder layer for a sequence of few rows,
// torch-free, on weights packed once (model/skinny_linear.h).
//
// Encoding one prompt runs twelve such layers (DistilBERT's six blocks, then TEMOS's six text
// layers) on 5-20 rows; encoding a short motion, six on up to 64. Through LibTorch each layer is
// about 25 operator calls whose dispatch and small-matrix BLAS calls cost more than the arithmetic:
// measured on the official size, a TEMOS text layer on 8 rows took 0.56 ms, its four linears 0.35
// ms of it. Here a layer is four packed products plus plain loops for attention, the norms and the
// activation.
//
// The arithmetic is torch.nn.TransformerEncoderLayer's (norm_first=False) and DistilBERT's
// TransformerBlock's, which are the same: q scaled by 1/sqrt(head width) after its projection,
// softmax attention over all rows (no padding: one prompt), x = norm1(x + out(attention)),
// x = norm2(x + ff2(act(ff1(x)))), LayerNorm with the biased variance, exact erf GELU or ReLU.
// Results differ from LibTorch's only by summation order (~1e-6 relative).
//
// The packed weights are a copy: whoever builds a layer must rebuild it when the weights change
// (the inference model builds them once after loading; training never uses them).
#pragma once

#include <vector>

#include "model/skinny_linear.h"

namespace tv {

// Row-major weights in torch's nn.Linear layout ([out, in]); read only by the constructor.
struct EncoderLayerWeights {
    int d_model = 0, ff_size = 0, heads = 0;
    float layer_norm_eps = 1e-5f;
    bool gelu = true;  // false: ReLU
    const float* qkv_weight = nullptr;  // [3 d, d]: q rows, then k, then v (nn.MultiheadAttention's in_proj)
    const float* qkv_bias = nullptr;    // [3 d]
    const float* out_weight = nullptr;  // [d, d]
    const float* out_bias = nullptr;
    const float* ff1_weight = nullptr;  // [ff, d]
    const float* ff1_bias = nullptr;
    const float* ff2_weight = nullptr;  // [d, ff]
    const float* ff2_bias = nullptr;
    const float* norm1_weight = nullptr;  // [d] each
    const float* norm1_bias = nullptr;
    const float* norm2_weight = nullptr;
    const float* norm2_bias = nullptr;
};

class PackedEncoderLayer {
public:
    // Rows per call, as SkinnyLinear.
    static constexpr int kMaxRows = SkinnyLinear::kMaxRows;
    // Whether this CPU and these sizes allow it (every product's width a multiple of 32, AVX-512F).
    static bool usable(int d_model, int ff_size, int heads);

    explicit PackedEncoderLayer(const EncoderLayerWeights& w);

    int d_model() const { return d_; }

    // x [rows, d_model] row-major, transformed in place; 1 <= rows <= kMaxRows. `parallel` is
    // given to the four products (the rest is a few percent of the work and stays serial).
    void apply(float* x, int rows, const ParallelFor& parallel = {}) const;

private:
    int d_, ff_, heads_;
    float eps_;
    bool gelu_;
    SkinnyLinear qkv_, out_, ff1_, ff2_;
    std::vector<float> norm1_weight_, norm1_bias_, norm2_weight_, norm2_bias_;
};

}  // namespace tv
