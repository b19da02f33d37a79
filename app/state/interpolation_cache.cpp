// interpolation_cache.cpp: see interpolation_cache.h.
#include "app/state/interpolation_cache.h"

#include <algorithm>
#include <cmath>

#include "app/state/prompt_history.h"

namespace tv {

std::string endpoint_key(const LatentEndpoint& e) {
    if (e.motion.frames() > 0) return "motion:" + e.motion.label;
    if (!e.motion_file.empty()) return "file:" + e.motion_file;
    return "text:" + normalise_prompt(e.text);
}

bool endpoint_empty(const LatentEndpoint& e) {
    return e.motion.frames() == 0 && e.motion_file.empty() && normalise_prompt(e.text).empty();
}

const LatentGaussian* InterpolationCache::find_encoding(const LatentEndpoint& e) const {
    auto it = encodings_.find(endpoint_key(e));
    return it == encodings_.end() ? nullptr : &it->second;
}

void InterpolationCache::store_encoding(const LatentEndpoint& e, LatentGaussian d) { encodings_[endpoint_key(e)] = std::move(d); }

int InterpolationCache::quantise_alpha(double alpha) {
    return static_cast<int>(std::lround(std::clamp(alpha, 0.0, 1.0) * 1000.0));
}

const Motion* InterpolationCache::find_decoded(const LatentEndpoint& a, const LatentEndpoint& b,
                                               const InterpolationOptions& o, double alpha) {
    auto it = decoded_.find(DecodedKey{endpoint_key(a), endpoint_key(b), o, quantise_alpha(alpha)});
    if (it == decoded_.end()) {
        ++misses_;
        return nullptr;
    }
    ++hits_;
    order_.splice(order_.begin(), order_, it->second.second);
    return &it->second.first;
}

void InterpolationCache::store_decoded(const LatentEndpoint& a, const LatentEndpoint& b, const InterpolationOptions& o,
                                       double alpha, Motion m) {
    DecodedKey key{endpoint_key(a), endpoint_key(b), o, quantise_alpha(alpha)};
    auto it = decoded_.find(key);
    if (it != decoded_.end()) {
        it->second.first = std::move(m);
        order_.splice(order_.begin(), order_, it->second.second);
        return;
    }
    order_.push_front(key);
    decoded_.emplace(key, std::make_pair(std::move(m), order_.begin()));
    while (decoded_.size() > max_decoded_) {
        decoded_.erase(order_.back());
        order_.pop_back();
    }
}

void InterpolationCache::clear() {
    encodings_.clear();
    decoded_.clear();
    order_.clear();
    hits_ = misses_ = 0;
}

}  // namespace tv
