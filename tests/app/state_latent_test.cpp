// Latent maths and the interpolation cache: what the interpolation slider and the latent map
// compute between the encoder and the decoder.
#include <cmath>

#include <gtest/gtest.h>

#include "app/state/interpolation_cache.h"
#include "app/state/latent_math.h"
#include "model/latent_interpolation.h"
#include "motion/error.h"

namespace tv {
namespace {

double norm(const Latent& v) {
    double s = 0;
    for (float x : v) s += double(x) * x;
    return std::sqrt(s);
}

TEST(LatentMath, LerpEndsAndMiddle) {
    const Latent a{1, 0, 2}, b{3, 4, -2};
    EXPECT_EQ(interpolate_latent(a, b, 0.0, false), a);
    EXPECT_EQ(interpolate_latent(a, b, 1.0, false), b);
    EXPECT_EQ(interpolate_latent(a, b, 0.5, false), (Latent{2, 2, 0}));
    EXPECT_THROW(interpolate_latent(a, Latent{1}, 0.5, false), InputError);
}

TEST(LatentMath, SlerpFollowsTheGreatCircleAndInterpolatesNorms) {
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

TEST(LatentMath, SharedEpsMovesOneSampleFromAToB) {
    const LatentDistribution a{{0, 0, 0}, {1, 1, 1}}, b{{10, 10, 10}, {2, 2, 2}};
    const Latent eps{1, -1, 0.5f};
    const Latent za = interpolate_between(a, b, 0.0f, InterpMethod::kLinear, InterpLatent::kSharedEps, eps, 0.5f);
    EXPECT_EQ(za, (Latent{0.5f, -0.5f, 0.25f}));
    const Latent zb = interpolate_between(a, b, 1.0f, InterpMethod::kLinear, InterpLatent::kSharedEps, eps, 0.5f);
    EXPECT_EQ(zb, (Latent{11, 9, 10.5f}));
    const Latent mean = interpolate_between(a, b, 1.0f, InterpMethod::kLinear, InterpLatent::kMean, eps, 0.5f);
    EXPECT_EQ(mean, b.mu);
}

TEST(LatentMath, StandardNormalIsDeterministicAndNormal) {
    const Latent x = standard_normal(42, 20000), y = standard_normal(42, 20000), z = standard_normal(43, 20000);
    EXPECT_EQ(x, y);
    EXPECT_NE(x, z);
    double mean = 0, var = 0;
    for (float v : x) mean += v;
    mean /= x.size();
    for (float v : x) var += (v - mean) * (v - mean);
    var /= x.size();
    EXPECT_NEAR(mean, 0.0, 0.03);
    EXPECT_NEAR(var, 1.0, 0.04);
    EXPECT_EQ(standard_normal(1, 7).size(), 7u);
}

TEST(LatentMath, PcaFindsThePlaneOfTheData) {
    // Points on a plane spanned by two known directions in 16-d, more spread along the first.
    Latent u(16, 0), v(16, 0);
    u[3] = 1;
    v[9] = 1;
    std::vector<Latent> pts;
    for (int i = 0; i < 40; ++i) {
        const float s = 5.0f * std::sin(i * 0.7f), t = 1.5f * std::cos(i * 1.3f);
        Latent p(16, 0.25f);
        for (int k = 0; k < 16; ++k) p[k] += s * u[k] + t * v[k];
        pts.push_back(p);
    }
    const Pca2 pca = fit_pca2(pts);
    ASSERT_TRUE(pca.valid());
    EXPECT_NEAR(std::abs(pca.axis[0][3]), 1.0, 1e-4);
    EXPECT_NEAR(std::abs(pca.axis[1][9]), 1.0, 1e-4);
    EXPECT_GT(pca.axis[0][3], 0);  // sign convention
    EXPECT_GT(pca.variance[0], pca.variance[1]);
    EXPECT_NEAR(pca.variance[0] + pca.variance[1], pca.total_variance, 1e-3 * pca.total_variance);
    // Projection then unprojection returns points of the plane exactly.
    float x, y;
    project_pca2(pca, pts[5], &x, &y);
    const Latent back = unproject_pca2(pca, x, y);
    for (int k = 0; k < 16; ++k) EXPECT_NEAR(back[k], pts[5][k], 1e-4);
    EXPECT_FALSE(fit_pca2({pts[0]}).valid());
}

TEST(InterpolationCache, EncodesEachEndpointOnce) {
    InterpolationCache cache;
    InterpEndpoint a{false, "A person walks"}, a2{false, " a person  walks"}, f{true, "/x/walk.bvh"};
    EXPECT_EQ(cache.find_encoding(a), nullptr);
    cache.store_encoding(a, {{1, 2}, {0.1f, 0.1f}});
    ASSERT_NE(cache.find_encoding(a2), nullptr);  // same sentence, other spacing and case
    EXPECT_EQ(cache.find_encoding(a2)->mu, (Latent{1, 2}));
    EXPECT_EQ(cache.find_encoding(f), nullptr);  // files never collide with texts
    EXPECT_TRUE(InterpEndpoint{}.empty());
    EXPECT_TRUE((InterpEndpoint{false, "   "}.empty()));
}

TEST(InterpolationCache, MemoisesDecodedMotionsPerSliderPositionAndChoice) {
    InterpolationCache cache(4);
    const InterpEndpoint a{false, "walk"}, b{false, "jump"};
    InterpChoice c;
    Motion m = make_motion(3, 12.5f);
    m.label = "half";
    EXPECT_EQ(cache.find_decoded(a, b, c, 0.5f), nullptr);
    cache.store_decoded(a, b, c, 0.5f, m);
    ASSERT_NE(cache.find_decoded(a, b, c, 0.5004f), nullptr);  // same 1/1000 step
    EXPECT_EQ(cache.find_decoded(a, b, c, 0.5004f)->label, "half");
    EXPECT_EQ(cache.find_decoded(a, b, c, 0.502f), nullptr);
    EXPECT_EQ(cache.find_decoded(b, a, c, 0.5f), nullptr);  // direction matters
    InterpChoice spherical = c;
    spherical.method = InterpMethod::kSpherical;
    EXPECT_EQ(cache.find_decoded(a, b, spherical, 0.5f), nullptr);
    InterpChoice longer = c;
    longer.frames = 80;
    EXPECT_EQ(cache.find_decoded(a, b, longer, 0.5f), nullptr);
    EXPECT_EQ(cache.hits(), 2);
}

TEST(InterpolationCache, EvictsTheLeastRecentlyUsed) {
    InterpolationCache cache(3);
    const InterpEndpoint a{false, "walk"}, b{false, "jump"};
    InterpChoice c;
    for (float alpha : {0.1f, 0.2f, 0.3f}) cache.store_decoded(a, b, c, alpha, make_motion(2, 12.5f));
    ASSERT_NE(cache.find_decoded(a, b, c, 0.1f), nullptr);  // 0.1 is now the most recent
    cache.store_decoded(a, b, c, 0.4f, make_motion(2, 12.5f));
    EXPECT_EQ(cache.decoded(), 3);
    EXPECT_NE(cache.find_decoded(a, b, c, 0.1f), nullptr);
    EXPECT_EQ(cache.find_decoded(a, b, c, 0.2f), nullptr);  // evicted
    cache.clear();
    EXPECT_EQ(cache.decoded(), 0);
    EXPECT_EQ(cache.encodings(), 0);
}

}  // namespace
}  // namespace tv
