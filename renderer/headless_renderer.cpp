// headless_renderer.cpp: see headless_renderer.h.
#include "renderer/headless_renderer.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace tv {

int default_supersample(int width, int height) {
    return (2 * width <= 4096 && 2 * height <= 4096) ? 2 : 1;
}

Image downsample(const Image& image, int factor) {
    if (factor <= 1) return image;
    if (image.width % factor || image.height % factor) throw std::runtime_error("downsample: size not a multiple of the factor");
    Image out;
    out.width = image.width / factor;
    out.height = image.height / factor;
    out.rgb.resize(static_cast<size_t>(out.width) * out.height * 3);
    const int n = factor * factor;
    const size_t in_row = static_cast<size_t>(image.width) * 3;
    std::vector<int> sums(in_row);
    for (int y = 0; y < out.height; ++y) {
        // Sum `factor` input rows, then `factor` columns: two streaming passes per output row.
        std::fill(sums.begin(), sums.end(), 0);
        for (int dy = 0; dy < factor; ++dy) {
            const std::uint8_t* row = image.rgb.data() + static_cast<size_t>(y * factor + dy) * in_row;
            for (size_t i = 0; i < in_row; ++i) sums[i] += row[i];
        }
        std::uint8_t* dst = out.rgb.data() + static_cast<size_t>(y) * out.width * 3;
        for (int x = 0; x < out.width; ++x)
            for (int c = 0; c < 3; ++c) {
                int sum = 0;
                for (int dx = 0; dx < factor; ++dx) sum += sums[(static_cast<size_t>(x) * factor + dx) * 3 + c];
                // Rounded integer mean: exact and platform-independent.
                dst[x * 3 + c] = static_cast<std::uint8_t>((sum + n / 2) / n);
            }
    }
    return out;
}

HeadlessRenderer::HeadlessRenderer() {
    context_ = create_headless_context();
    renderer_string_ = gl_renderer_string();
    renderer_ = std::make_unique<SceneRenderer>();
}

HeadlessRenderer::~HeadlessRenderer() {
    // GL objects go before their context.
    target_.reset();
    renderer_.reset();
    context_.reset();
}

OffscreenTarget& HeadlessRenderer::target(int width, int height) {
    if (!target_ || target_->width() != width || target_->height() != height) {
        target_.reset();
        target_ = std::make_unique<OffscreenTarget>(width, height);
    }
    return *target_;
}

Image HeadlessRenderer::render(const Scene& scene, const Camera& camera, int width, int height, int supersample) {
    const int k = std::max(1, supersample);
    OffscreenTarget& t = target(width * k, height * k);
    t.bind();
    renderer_->set_pixel_ratio(static_cast<float>(k));
    renderer_->render(scene, camera, width * k, height * k);
    renderer_->set_pixel_ratio(1.0f);
    return downsample(t.read(), k);
}

void HeadlessRenderer::render_only(const Scene& scene, const Camera& camera, int width, int height) {
    OffscreenTarget& t = target(width, height);
    t.bind();
    renderer_->render(scene, camera, width, height);
    t.finish();
}

}  // namespace tv
