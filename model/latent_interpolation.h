// latent_interpolation.h: the one lerp and slerp of latents (torch-free), used by
// Temos::interpolation_latents (model/temos.h; the CLI and the window's slider both go through it)
// and by the window's latent map for the path it draws, so all give the same latent for an alpha.
#pragma once

#include <vector>

namespace tv {

// (1 - alpha) a + alpha b, or with `spherical` the great-circle interpolation of the directions with
// the norms interpolated linearly (latents are not unit vectors); where the circle is undefined
// ((anti)parallel or zero vectors) spherical falls back to linear. Throws InputError when the sizes
// differ.
std::vector<float> interpolate_latent(const std::vector<float>& a, const std::vector<float>& b, double alpha,
                                      bool spherical);

// interpolate_latent at each alpha; also refuses empty latents.
std::vector<std::vector<float>> interpolate_latents(const std::vector<float>& a, const std::vector<float>& b,
                                                    const std::vector<double>& alphas, bool spherical);

}  // namespace tv
