// latent_math.cpp: see latent_math.h.
#include "app/state/latent_math.h"

#include "model/latent_interpolation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tv {

namespace {

double dot(const Latent& a, const Latent& b) {
    double s = 0;
    for (size_t i = 0; i < a.size(); ++i) s += static_cast<double>(a[i]) * b[i];
    return s;
}

void check_same_size(const Latent& a, const Latent& b) {
    if (a.size() != b.size())
        throw std::invalid_argument("latent sizes differ: " + std::to_string(a.size()) + " vs " + std::to_string(b.size()));
}

std::uint64_t splitmix64(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

}  // namespace

Latent sample_latent(const LatentDistribution& d, const Latent& eps, float fact) {
    Latent z = d.mu;
    if (eps.empty() || d.sigma.empty()) return z;
    check_same_size(d.mu, eps);
    check_same_size(d.mu, d.sigma);
    for (size_t i = 0; i < z.size(); ++i) z[i] += fact * d.sigma[i] * eps[i];
    return z;
}

Latent interpolate_between(const LatentDistribution& a, const LatentDistribution& b, float alpha, InterpMethod method,
                           InterpLatent mode, const Latent& eps, float fact) {
    const Latent za = mode == InterpLatent::kMean ? a.mu : sample_latent(a, eps, fact);
    const Latent zb = mode == InterpLatent::kMean ? b.mu : sample_latent(b, eps, fact);
    return interpolate_latent(za, zb, alpha, method == InterpMethod::kSpherical);
}

Latent standard_normal(std::uint64_t seed, int dim) {
    std::uint64_t state = seed;
    Latent out(static_cast<size_t>(std::max(dim, 0)));
    for (size_t i = 0; i < out.size(); i += 2) {
        // 53-bit uniforms in (0, 1]; u1 > 0 keeps the log finite.
        const double u1 = (static_cast<double>(splitmix64(state) >> 11) + 1.0) / 9007199254740992.0;
        const double u2 = static_cast<double>(splitmix64(state) >> 11) / 9007199254740992.0;
        const double r = std::sqrt(-2.0 * std::log(u1));
        out[i] = static_cast<float>(r * std::cos(2.0 * M_PI * u2));
        if (i + 1 < out.size()) out[i + 1] = static_cast<float>(r * std::sin(2.0 * M_PI * u2));
    }
    return out;
}

Pca2 fit_pca2(const std::vector<Latent>& points) {
    Pca2 pca;
    if (points.size() < 2) return pca;
    const size_t d = points[0].size(), n = points.size();
    for (const Latent& p : points) check_same_size(points[0], p);
    std::vector<double> mean(d, 0.0);
    for (const Latent& p : points)
        for (size_t i = 0; i < d; ++i) mean[i] += p[i];
    for (double& m : mean) m /= static_cast<double>(n);
    // Centred data, n x d; the covariance is applied as X^T (X v) so we never form the d x d matrix.
    std::vector<double> x(n * d);
    double total = 0;
    for (size_t r = 0; r < n; ++r)
        for (size_t i = 0; i < d; ++i) {
            x[r * d + i] = points[r][i] - mean[i];
            total += x[r * d + i] * x[r * d + i];
        }
    pca.mean.assign(mean.begin(), mean.end());
    pca.total_variance = static_cast<float>(total / static_cast<double>(n));
    std::vector<std::vector<double>> found;
    for (int k = 0; k < 2; ++k) {
        std::vector<double> v(d);
        // Deterministic start that is not orthogonal to typical data: a row of the data itself.
        for (size_t i = 0; i < d; ++i) v[i] = x[(static_cast<size_t>(k) % n) * d + i] + 1e-3 * static_cast<double>((i * 7 + 3) % 11);
        double lambda = 0;
        for (int iter = 0; iter < 300; ++iter) {
            for (const auto& f : found) {  // deflation: stay orthogonal to earlier axes
                double p = 0;
                for (size_t i = 0; i < d; ++i) p += v[i] * f[i];
                for (size_t i = 0; i < d; ++i) v[i] -= p * f[i];
            }
            std::vector<double> xv(n, 0.0), w(d, 0.0);
            for (size_t r = 0; r < n; ++r)
                for (size_t i = 0; i < d; ++i) xv[r] += x[r * d + i] * v[i];
            for (size_t r = 0; r < n; ++r)
                for (size_t i = 0; i < d; ++i) w[i] += x[r * d + i] * xv[r];
            for (const auto& f : found) {
                double p = 0;
                for (size_t i = 0; i < d; ++i) p += w[i] * f[i];
                for (size_t i = 0; i < d; ++i) w[i] -= p * f[i];
            }
            double norm = 0;
            for (double wi : w) norm += wi * wi;
            norm = std::sqrt(norm);
            if (norm < 1e-20) break;
            double change = 0;
            for (size_t i = 0; i < d; ++i) {
                const double nv = w[i] / norm;
                change += std::abs(nv - v[i]);
                v[i] = nv;
            }
            lambda = norm / static_cast<double>(n);
            if (change < 1e-10) break;
        }
        double vn = 0;
        for (double vi : v) vn += vi * vi;
        vn = std::sqrt(vn);
        if (vn < 1e-20) v.assign(d, 0.0);
        else for (double& vi : v) vi /= vn;
        // Sign convention: the largest-magnitude component is positive.
        size_t arg = 0;
        for (size_t i = 1; i < d; ++i)
            if (std::abs(v[i]) > std::abs(v[arg])) arg = i;
        if (v[arg] < 0) for (double& vi : v) vi = -vi;
        found.push_back(v);
        pca.axis[k].assign(v.begin(), v.end());
        pca.variance[k] = static_cast<float>(lambda);
    }
    return pca;
}

void project_pca2(const Pca2& pca, const Latent& z, float* x, float* y) {
    double px = 0, py = 0;
    for (size_t i = 0; i < pca.mean.size() && i < z.size(); ++i) {
        const double c = z[i] - pca.mean[i];
        px += c * pca.axis[0][i];
        py += c * pca.axis[1][i];
    }
    *x = static_cast<float>(px);
    *y = static_cast<float>(py);
}

Latent unproject_pca2(const Pca2& pca, float x, float y) {
    Latent z = pca.mean;
    for (size_t i = 0; i < z.size(); ++i) z[i] += x * pca.axis[0][i] + y * pca.axis[1][i];
    return z;
}

}  // namespace tv
