// packed_encoder_layer.cpp: see packed_encoder_layer.h.
#include "model/packed_encoder_layer.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

namespace tv {
namespace {

// x[r] = LayerNorm(x[r] + add[r]) over d values, for every row.
void add_and_norm(float* x, const float* add, int rows, int d, const std::vector<float>& weight,
                  const std::vector<float>& bias, float eps) {
    for (int r = 0; r < rows; ++r) {
        float* row = x + static_cast<size_t>(r) * d;
        const float* a = add + static_cast<size_t>(r) * d;
        double sum = 0;
        for (int i = 0; i < d; ++i) {
            row[i] += a[i];
            sum += row[i];
        }
        const double mean = sum / d;
        double var = 0;
        for (int i = 0; i < d; ++i) var += (row[i] - mean) * (row[i] - mean);
        const float inv = static_cast<float>(1.0 / std::sqrt(var / d + eps));
        const float m = static_cast<float>(mean);
        for (int i = 0; i < d; ++i) row[i] = (row[i] - m) * inv * weight[i] + bias[i];
    }
}

// Attention of every row to every row, head by head: qkv [rows, 3 d] -> ctx [rows, d].
void attend(const float* qkv, int rows, int d, int heads, float* ctx) {
    const int hd = d / heads;
    const size_t stride = static_cast<size_t>(3) * d;
    const float scale = static_cast<float>(1.0 / std::sqrt(static_cast<double>(hd)));
    std::vector<float> p(static_cast<size_t>(rows)), q(static_cast<size_t>(hd));
    for (int h = 0; h < heads; ++h)
        for (int i = 0; i < rows; ++i) {
            const float* q_row = qkv + i * stride + static_cast<size_t>(h) * hd;
            for (int c = 0; c < hd; ++c) q[c] = q_row[c] * scale;  // scaled before the product, as torch
            float top = -INFINITY;
            for (int j = 0; j < rows; ++j) {
                const float* k = qkv + j * stride + d + static_cast<size_t>(h) * hd;
                float s = 0;
                for (int c = 0; c < hd; ++c) s += q[c] * k[c];
                p[j] = s;
                top = std::max(top, s);
            }
            float total = 0;
            for (int j = 0; j < rows; ++j) total += p[j] = std::exp(p[j] - top);
            float* out = ctx + static_cast<size_t>(i) * d + static_cast<size_t>(h) * hd;
            std::fill(out, out + hd, 0.0f);
            for (int j = 0; j < rows; ++j) {
                const float* v = qkv + j * stride + 2 * static_cast<size_t>(d) + static_cast<size_t>(h) * hd;
                const float wj = p[j] / total;
                for (int c = 0; c < hd; ++c) out[c] += wj * v[c];
            }
        }
}

}  // namespace

bool PackedEncoderLayer::usable(int d_model, int ff_size, int heads) {
    return heads > 0 && d_model % heads == 0 && SkinnyLinear::usable(d_model) && SkinnyLinear::usable(ff_size);
}

PackedEncoderLayer::PackedEncoderLayer(const EncoderLayerWeights& w)
    : d_(w.d_model),
      ff_(w.ff_size),
      heads_(w.heads),
      eps_(w.layer_norm_eps),
      gelu_(w.gelu),
      qkv_(w.qkv_weight, w.qkv_bias, 3 * w.d_model, w.d_model),
      out_(w.out_weight, w.out_bias, w.d_model, w.d_model),
      ff1_(w.ff1_weight, w.ff1_bias, w.ff_size, w.d_model),
      ff2_(w.ff2_weight, w.ff2_bias, w.d_model, w.ff_size),
      norm1_weight_(w.norm1_weight, w.norm1_weight + w.d_model),
      norm1_bias_(w.norm1_bias, w.norm1_bias + w.d_model),
      norm2_weight_(w.norm2_weight, w.norm2_weight + w.d_model),
      norm2_bias_(w.norm2_bias, w.norm2_bias + w.d_model) {
    if (!usable(d_, ff_, heads_)) throw std::invalid_argument("PackedEncoderLayer: sizes or CPU not supported");
}

void PackedEncoderLayer::apply(float* x, int rows, const ParallelFor& parallel) const {
    if (rows < 1 || rows > kMaxRows) throw std::invalid_argument("PackedEncoderLayer: rows out of range");
    const size_t n = static_cast<size_t>(rows);
    std::vector<float> qkv(n * 3 * d_), ctx(n * d_), y(n * d_), hidden(n * ff_);
    qkv_.apply(x, rows, qkv.data(), parallel);
    attend(qkv.data(), rows, d_, heads_, ctx.data());
    out_.apply(ctx.data(), rows, y.data(), parallel);
    add_and_norm(x, y.data(), rows, d_, norm1_weight_, norm1_bias_, eps_);
    ff1_.apply(x, rows, hidden.data(), parallel);
    const float inv_sqrt2 = static_cast<float>(1.0 / std::sqrt(2.0));
    for (float& v : hidden) v = gelu_ ? 0.5f * v * (1.0f + std::erf(v * inv_sqrt2)) : std::max(v, 0.0f);
    ff2_.apply(hidden.data(), rows, y.data(), parallel);
    add_and_norm(x, y.data(), rows, d_, norm2_weight_, norm2_bias_, eps_);
}

}  // namespace tv
