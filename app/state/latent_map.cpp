// latent_map.cpp: see latent_map.h.
#include "app/state/latent_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tv {

namespace {

void check_same_size(const Latent& a, const Latent& b) {
    if (a.size() != b.size())
        throw std::invalid_argument("latent sizes differ: " + std::to_string(a.size()) + " vs " + std::to_string(b.size()));
}

}  // namespace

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
