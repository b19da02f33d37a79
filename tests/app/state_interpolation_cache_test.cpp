// The interpolation memo (app/state/interpolation_cache.h): what makes the slider live. Each end is
// encoded once; decoded motions are kept per alpha and per interpolation options.
#include <gtest/gtest.h>

#include "app/state/interpolation_cache.h"

namespace tv {
namespace {

TEST(InterpolationCache, EncodesEachEndpointOnce) {
    InterpolationCache cache;
    const LatentEndpoint a = LatentEndpoint::from_text("A person walks"), a2 = LatentEndpoint::from_text(" a person  walks"),
                         f = LatentEndpoint::from_file("/x/walk.bvh");
    EXPECT_EQ(cache.find_encoding(a), nullptr);
    cache.store_encoding(a, {{1, 2}, {-4.6f, -4.6f}, {0.1f, 0.1f}});
    ASSERT_NE(cache.find_encoding(a2), nullptr);  // same sentence, other spacing and case
    EXPECT_EQ(cache.find_encoding(a2)->mu, (std::vector<float>{1, 2}));
    EXPECT_EQ(cache.find_encoding(f), nullptr);  // files never collide with texts
    EXPECT_TRUE(endpoint_empty(LatentEndpoint{}));
    EXPECT_TRUE(endpoint_empty(LatentEndpoint::from_text("   ")));
    EXPECT_FALSE(endpoint_empty(f));
}

TEST(InterpolationCache, MemoisesDecodedMotionsPerSliderPositionAndChoice) {
    InterpolationCache cache(4);
    const LatentEndpoint a = LatentEndpoint::from_text("walk"), b = LatentEndpoint::from_text("jump");
    InterpolationOptions c;
    Motion m = make_motion(3, 12.5f);
    m.label = "half";
    EXPECT_EQ(cache.find_decoded(a, b, c, 0.5f), nullptr);
    cache.store_decoded(a, b, c, 0.5f, m);
    ASSERT_NE(cache.find_decoded(a, b, c, 0.5004f), nullptr);  // same 1/1000 step
    EXPECT_EQ(cache.find_decoded(a, b, c, 0.5004f)->label, "half");
    EXPECT_EQ(cache.find_decoded(a, b, c, 0.502f), nullptr);
    EXPECT_EQ(cache.find_decoded(b, a, c, 0.5f), nullptr);  // direction matters
    InterpolationOptions spherical = c;
    spherical.spherical = true;
    EXPECT_EQ(cache.find_decoded(a, b, spherical, 0.5f), nullptr);
    InterpolationOptions other_steps = c;
    other_steps.steps = 9;  // not part of the key: the motion at one alpha is the same
    EXPECT_NE(cache.find_decoded(a, b, other_steps, 0.5f), nullptr);
    InterpolationOptions longer = c;
    longer.frames = 80;
    EXPECT_EQ(cache.find_decoded(a, b, longer, 0.5f), nullptr);
    EXPECT_EQ(cache.hits(), 3);
}

TEST(InterpolationCache, EvictsTheLeastRecentlyUsed) {
    InterpolationCache cache(3);
    const LatentEndpoint a = LatentEndpoint::from_text("walk"), b = LatentEndpoint::from_text("jump");
    InterpolationOptions c;
    for (double alpha : {0.1, 0.2, 0.3}) cache.store_decoded(a, b, c, alpha, make_motion(2, 12.5f));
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
