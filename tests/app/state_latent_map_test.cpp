// The latent map's projection (app/state/latent_map.h): the PCA finds the plane of the data, and a
// click maps back to a latent of that plane.
#include <cmath>

#include <gtest/gtest.h>

#include "app/state/latent_map.h"

namespace tv {
namespace {

TEST(LatentMap, PcaFindsThePlaneOfTheData) {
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

}  // namespace
}  // namespace tv
