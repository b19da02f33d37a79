// skinny_linear.cpp: see skinny_linear.h.
#include "model/skinny_linear.h"

#include <immintrin.h>

#include <algorithm>
#include <cstddef>

namespace tv {
namespace {

constexpr int kPanel = 16;  // floats of one AVX-512 register

// Rows m0..m0+mm-1 of x against the two panels starting at output column n0.
__attribute__((target("avx512f"))) void two_panels(const float* x, int mm, int K, const float* p0, const float* p1,
                                                   const float* bias, int N, int n0, float* y) {
    __m512 a0[8], a1[8];
    for (int i = 0; i < 8; ++i) a0[i] = a1[i] = _mm512_setzero_ps();
    for (int k = 0; k < K; ++k) {
        _mm_prefetch(reinterpret_cast<const char*>(p0 + static_cast<size_t>(k + 16) * kPanel), _MM_HINT_T0);
        _mm_prefetch(reinterpret_cast<const char*>(p1 + static_cast<size_t>(k + 16) * kPanel), _MM_HINT_T0);
        const __m512 w0 = _mm512_loadu_ps(p0 + static_cast<size_t>(k) * kPanel);
        const __m512 w1 = _mm512_loadu_ps(p1 + static_cast<size_t>(k) * kPanel);
        for (int i = 0; i < mm; ++i) {
            const __m512 xv = _mm512_set1_ps(x[static_cast<size_t>(i) * K + k]);
            a0[i] = _mm512_fmadd_ps(xv, w0, a0[i]);
            a1[i] = _mm512_fmadd_ps(xv, w1, a1[i]);
        }
    }
    const __m512 b0 = _mm512_loadu_ps(bias + n0), b1 = _mm512_loadu_ps(bias + n0 + kPanel);
    for (int i = 0; i < mm; ++i) {
        _mm512_storeu_ps(y + static_cast<size_t>(i) * N + n0, _mm512_add_ps(a0[i], b0));
        _mm512_storeu_ps(y + static_cast<size_t>(i) * N + n0 + kPanel, _mm512_add_ps(a1[i], b1));
    }
}

}  // namespace

bool SkinnyLinear::usable(int out) { return out > 0 && out % (2 * kPanel) == 0 && __builtin_cpu_supports("avx512f"); }

SkinnyLinear::SkinnyLinear(const float* weight, const float* bias, int out, int in)
    : out_(out), in_(in), panels_(static_cast<size_t>(out) * in), bias_(static_cast<size_t>(out), 0.0f) {
    // 16x16 tiles, so that both the rows read and the panel written stay in the cache (a plain
    // transpose of DistilBERT's 42 M weights took 0.4 s, a start-up cost of every prompt).
    for (int n0 = 0; n0 < out; n0 += kPanel)
        for (int k0 = 0; k0 < in; k0 += kPanel)
            for (int j = 0; j < kPanel; ++j) {
                const float* row = weight + static_cast<size_t>(n0 + j) * in;
                for (int k = k0; k < std::min(in, k0 + kPanel); ++k)
                    panels_[static_cast<size_t>(n0) * in + static_cast<size_t>(k) * kPanel + j] = row[k];
            }
    if (bias) std::copy(bias, bias + out, bias_.begin());
}

void SkinnyLinear::apply(const float* x, int rows, float* y, const ParallelFor& parallel) const {
    // Rows in groups of 8 (16 accumulators of 32 registers); every weight is read once per group.
    const auto columns = [&](int begin, int end) {
        for (int pair = begin; pair < end; ++pair) {
            const int n0 = pair * 2 * kPanel;
            const float* p0 = panels_.data() + static_cast<size_t>(n0) * in_;
            const float* p1 = p0 + static_cast<size_t>(kPanel) * in_;
            for (int m0 = 0; m0 < rows; m0 += 8)
                two_panels(x + static_cast<size_t>(m0) * in_, std::min(8, rows - m0), in_, p0, p1, bias_.data(), out_,
                           n0, y + static_cast<size_t>(m0) * out_);
        }
    };
    const int pairs = out_ / (2 * kPanel);
    if (parallel) parallel(pairs, columns);
    else columns(0, pairs);
}

}  // namespace tv
