// The one lerp and slerp of latents (model/latent_interpolation.h), which the CLI's --interpolate,
// the window's slider and the latent map's path all use.
#include <cmath>

#include <gtest/gtest.h>

#include "model/latent_interpolation.h"
#include "motion/error.h"

namespace tv {
namespace {

using Latent = std::vector<float>;

double norm(const Latent& v) {
    double s = 0;
    for (float x : v) s += double(x) * x;
    return std::sqrt(s);
}

TEST(LatentInterpolation, LerpEndsAndMiddle) {
    const Latent a{1, 0, 2}, b{3, 4, -2};
    EXPECT_EQ(interpolate_latent(a, b, 0.0, false), a);
    EXPECT_EQ(interpolate_latent(a, b, 1.0, false), b);
    EXPECT_EQ(interpolate_latent(a, b, 0.5, false), (Latent{2, 2, 0}));
    EXPECT_THROW(interpolate_latent(a, Latent{1}, 0.5, false), InputError);
}

TEST(LatentInterpolation, SlerpFollowsTheGreatCircleAndInterpolatesNorms) {
    const Latent a{1, 0}, b{0, 2};
    const Latent m = interpolate_latent(a, b, 0.5, true);
    EXPECT_NEAR(m[0] / norm(m), std::sqrt(0.5), 1e-6);  // 45 degrees
    EXPECT_NEAR(m[1] / norm(m), std::sqrt(0.5), 1e-6);
    EXPECT_NEAR(norm(m), 1.5, 1e-6);
    const Latent e0 = interpolate_latent(a, b, 0.0, true), e1 = interpolate_latent(a, b, 1.0, true);
    EXPECT_NEAR(e0[0], 1, 1e-6);
    EXPECT_NEAR(e1[1], 2, 1e-6);
    // Parallel and zero vectors fall back to lerp instead of dividing by sin(0).
    EXPECT_EQ(interpolate_latent(Latent{1, 1}, Latent{2, 2}, 0.5, true), (Latent{1.5f, 1.5f}));
    EXPECT_EQ(interpolate_latent(Latent{0, 0}, Latent{2, 2}, 0.5, true), (Latent{1, 1}));
}

}  // namespace
}  // namespace tv
