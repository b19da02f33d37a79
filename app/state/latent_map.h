// latent_math.h: the vector maths of the latent-space tools (interpolation, sampling with a shared
// eps, the PCA of the latent map), on plain float vectors so it is testable without the model.
//
// The model layer encodes texts and motions into distributions N(mu, sigma^2) of dimension 256 and
// decodes latents; the GUI does the cheap maths between those two calls here, which is what lets the
// interpolation slider re-decode live without re-encoding anything.
#pragma once

#include <cstdint>
#include <vector>

namespace tv {

using Latent = std::vector<float>;

// What an encoder returns for one text or motion.
struct LatentDistribution {
    Latent mu;
    Latent sigma;  // empty: treated as zeros (a point, e.g. a latent picked on the map)
};

enum class InterpMethod { kLinear, kSpherical };
// kMean interpolates mu; kSharedEps interpolates mu + fact*sigma*eps with one eps for both ends, so
// a diverse sample moves smoothly from A to B instead of jumping between unrelated draws.
enum class InterpLatent { kMean, kSharedEps };

// mu + fact * sigma * eps (eps may be empty: then mu).
Latent sample_latent(const LatentDistribution& d, const Latent& eps, float fact);
// The latent between two endpoint distributions under the given choices (the interpolation itself
// is the model's, model/latent_interpolation.h, so the slider and `temos-viz --interpolate` agree).
Latent interpolate_between(const LatentDistribution& a, const LatentDistribution& b, float alpha, InterpMethod method,
                           InterpLatent mode, const Latent& eps, float fact);

// Deterministic standard-normal vector for a seed (splitmix64 + Box-Muller), identical on every
// platform, unlike std::normal_distribution whose algorithm is left to the library.
Latent standard_normal(std::uint64_t seed, int dim);

// A 2D principal-component projection fitted on a set of latents.
struct Pca2 {
    Latent mean;
    Latent axis[2];            // unit principal directions
    float variance[2] = {0, 0};  // variance along each axis
    float total_variance = 0;  // sum over all dimensions, for the "explained" readout
    bool valid() const { return !mean.empty(); }
};

// Fits the top two components by power iteration with deflation (d=256 and a few hundred points:
// well under a millisecond; no LAPACK needed). Axes are sign-normalised (largest component positive)
// so the map does not flip between refits. Needs at least 2 points of equal dimension.
Pca2 fit_pca2(const std::vector<Latent>& points);
// Coordinates of `z` on the two axes.
void project_pca2(const Pca2& pca, const Latent& z, float* x, float* y);
// The latent at map coordinates (x, y): mean + x*axis0 + y*axis1 (for "click decodes that point").
Latent unproject_pca2(const Pca2& pca, float x, float y);

}  // namespace tv
