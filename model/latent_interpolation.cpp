// latent_interpolation.cpp: see latent_interpolation.h.
#include "model/latent_interpolation.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "motion/error.h"

namespace tv {

std::vector<float> interpolate_latent(const std::vector<float>& a, const std::vector<float>& b, double alpha,
                                      bool spherical) {
    if (a.size() != b.size())
        throw InputError("interpolation: latents of different sizes (" + std::to_string(a.size()) + " and " +
                         std::to_string(b.size()) + ")");
    double na = 0, nb = 0, dot = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        na += double(a[i]) * a[i];
        nb += double(b[i]) * b[i];
        dot += double(a[i]) * b[i];
    }
    na = std::sqrt(na);
    nb = std::sqrt(nb);
    const double omega = na > 0 && nb > 0 ? std::acos(std::clamp(dot / (na * nb), -1.0, 1.0)) : 0.0;
    std::vector<float> z(a.size());
    if (spherical && std::sin(omega) > 1e-6) {
        const double s = std::sin(omega);
        const double wa = std::sin((1 - alpha) * omega) / s / na, wb = std::sin(alpha * omega) / s / nb;
        const double norm = (1 - alpha) * na + alpha * nb;
        for (size_t i = 0; i < a.size(); ++i) z[i] = static_cast<float>(norm * (wa * a[i] + wb * b[i]));
    } else {
        for (size_t i = 0; i < a.size(); ++i) z[i] = static_cast<float>((1 - alpha) * a[i] + alpha * b[i]);
    }
    return z;
}

std::vector<std::vector<float>> interpolate_latents(const std::vector<float>& a, const std::vector<float>& b,
                                                    const std::vector<double>& alphas, bool spherical) {
    if (a.empty() || b.empty()) throw InputError("interpolation: empty latent");
    std::vector<std::vector<float>> out;
    out.reserve(alphas.size());
    for (double alpha : alphas) out.push_back(interpolate_latent(a, b, alpha, spherical));
    return out;
}

}  // namespace tv
