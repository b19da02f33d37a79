// The packed few-row linear of DistilBERT (model/skinny_linear.h) against a plain double-precision
// reference: every row count up to kMaxRows, with and without a bias.
#include <cmath>
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "model/skinny_linear.h"

namespace tv {
namespace {

TEST(SkinnyLinear, MatchesThePlainProductForEveryRowCount) {
    constexpr int kOut = 96, kIn = 50;
    if (!SkinnyLinear::usable(kOut)) GTEST_SKIP() << "skipped: this CPU has no AVX-512F";
    EXPECT_FALSE(SkinnyLinear::usable(48)) << "outputs come in pairs of 16-column panels";
    std::mt19937 rng(3);
    std::normal_distribution<float> normal;
    std::vector<float> w(kOut * kIn), b(kOut), x(SkinnyLinear::kMaxRows * kIn);
    for (float& v : w) v = normal(rng);
    for (float& v : b) v = normal(rng);
    for (float& v : x) v = normal(rng);
    for (const bool with_bias : {true, false}) {
        const SkinnyLinear lin(w.data(), with_bias ? b.data() : nullptr, kOut, kIn);
        for (int rows = 1; rows <= SkinnyLinear::kMaxRows; ++rows) {
            std::vector<float> y(static_cast<size_t>(rows) * kOut, -1.0f);
            lin.apply(x.data(), rows, y.data());
            double worst = 0;
            for (int m = 0; m < rows; ++m)
                for (int n = 0; n < kOut; ++n) {
                    double ref = with_bias ? b[n] : 0.0;
                    for (int k = 0; k < kIn; ++k) ref += static_cast<double>(x[m * kIn + k]) * w[n * kIn + k];
                    worst = std::max(worst, std::abs(ref - y[m * kOut + n]));
                }
            EXPECT_LT(worst, 1e-4) << rows << " rows, bias " << with_bias;
        }
    }
}

TEST(SkinnyLinear, SplittingTheColumnsBetweenThreadsGivesTheSameBits) {
    constexpr int kOut = 160, kIn = 40, kRows = 11;
    if (!SkinnyLinear::usable(kOut)) GTEST_SKIP() << "skipped: this CPU has no AVX-512F";
    std::mt19937 rng(4);
    std::normal_distribution<float> normal;
    std::vector<float> w(kOut * kIn), b(kOut), x(kRows * kIn);
    for (auto* v : {&w, &b, &x})
        for (float& e : *v) e = normal(rng);
    const SkinnyLinear lin(w.data(), b.data(), kOut, kIn);
    std::vector<float> serial(kRows * kOut), split(kRows * kOut, -1.0f);
    lin.apply(x.data(), kRows, serial.data());
    std::vector<std::pair<int, int>> parts;
    const ParallelFor two_threads = [&](int n, const std::function<void(int, int)>& body) {
        std::thread other(body, 0, n / 2);
        body(n / 2, n);
        other.join();
        parts.push_back({n / 2, n});
    };
    lin.apply(x.data(), kRows, split.data(), two_threads);
    ASSERT_EQ(parts.size(), 1u);
    EXPECT_EQ(parts[0].second, kOut / 32) << "the work is split by pairs of 16-column panels";
    EXPECT_EQ(serial, split);
    // A part computes its own columns and no others.
    std::vector<float> first_part(kRows * kOut, -1.0f);
    lin.apply(x.data(), kRows, first_part.data(), [](int, const std::function<void(int, int)>& body) { body(0, 2); });
    for (int m = 0; m < kRows; ++m)
        for (int n = 0; n < kOut; ++n)
            ASSERT_EQ(first_part[m * kOut + n], n < 64 ? serial[m * kOut + n] : -1.0f) << m << ", " << n;
}

}  // namespace
}  // namespace tv
