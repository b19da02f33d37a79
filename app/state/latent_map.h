// latent_map.h: the 2D map of the latent space: a principal-component projection of the latents on
// screen (samples, imported motions, reference sentences, interpolation ends), on plain float
// vectors so it is testable without the model. Clicking the map decodes the latent under the mouse,
// which unproject_pca2 gives.
#pragma once

#include <vector>

namespace tv {

using Latent = std::vector<float>;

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
