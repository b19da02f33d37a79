// The limb-weighted reconstruction loss (train --limb-weight): weight 1 is the paper's plain
// SmoothL1 sum, and an error in a wrist or ankle coordinate counts W times while any other dim
// counts once.
#include <gtest/gtest.h>

#include <algorithm>

#include <torch/torch.h>

#include "motion/body_stats.h"
#include "motion/features.h"
#include "train/train_torch.h"

namespace tv::training {
namespace {

// SmoothL1 of an error of 0.5 (inside its quadratic part): 0.5 * 0.5^2.
constexpr double kLossOfHalf = 0.125;

torch::Tensor with_error_at(int dim) {
    auto x = torch::zeros({2, 5, kNumFeatures});
    x.index_put_({1, 3, dim}, 0.5);
    return x;
}

TEST(Losses, LimbWeightCountsTheWristsAndAnklesOnly) {
    const auto target = torch::zeros({2, 5, kNumFeatures});
    EXPECT_FALSE(reconstruction_dim_weights(1.0).defined());
    const auto w = reconstruction_dim_weights(4.0);
    ASSERT_EQ(w.numel(), kNumFeatures);
    EXPECT_DOUBLE_EQ(w.sum().item<double>(), kNumFeatures + 3.0 * 12);  // 12 dims at 4 instead of 1

    for (int joint = 1; joint < kNumJoints; ++joint) {
        const bool limb_end = std::find(kLimbEndJoints.begin(), kLimbEndJoints.end(), joint) != kLimbEndJoints.end();
        for (int k = 0; k < 3; ++k) {
            const auto out = with_error_at(local_feature_dim(joint) + k);
            EXPECT_DOUBLE_EQ(reconstruction_sum(out, target, {}).item<double>(), kLossOfHalf);
            EXPECT_NEAR(reconstruction_sum(out, target, w).item<double>(), (limb_end ? 4 : 1) * kLossOfHalf, 1e-9)
                << "joint " << joint << " axis " << k;
        }
    }
    for (int dim : {kFeatRootHeight, kFeatDTheta, kFeatVelX, kFeatVelZ})
        EXPECT_NEAR(reconstruction_sum(with_error_at(dim), target, w).item<double>(), kLossOfHalf, 1e-9) << dim;
}

}  // namespace
}  // namespace tv::training
