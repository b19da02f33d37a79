// interpolation_cache.cpp: see interpolation_cache.h.
#include "app/state/interpolation_cache.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "app/state/prompt_history.h"

namespace tv {

std::string InterpEndpoint::key() const { return is_file ? "file:" + value : "text:" + normalise_prompt(value); }

bool InterpEndpoint::empty() const { return is_file ? value.empty() : normalise_prompt(value).empty(); }

bool InterpChoice::operator<(const InterpChoice& o) const {
    return std::make_tuple(static_cast<int>(method), static_cast<int>(latent), fact, seed, frames) <
           std::make_tuple(static_cast<int>(o.method), static_cast<int>(o.latent), o.fact, o.seed, o.frames);
}

const LatentDistribution* InterpolationCache::find_encoding(const InterpEndpoint& e) const {
    auto it = encodings_.find(e.key());
    return it == encodings_.end() ? nullptr : &it->second;
}

void InterpolationCache::store_encoding(const InterpEndpoint& e, LatentDistribution d) { encodings_[e.key()] = std::move(d); }

int InterpolationCache::quantise_alpha(float alpha) {
    return static_cast<int>(std::lround(std::clamp(alpha, 0.0f, 1.0f) * 1000.0f));
}

const Motion* InterpolationCache::find_decoded(const InterpEndpoint& a, const InterpEndpoint& b, const InterpChoice& c,
                                               float alpha) {
    auto it = decoded_.find(DecodedKey{a.key(), b.key(), c, quantise_alpha(alpha)});
    if (it == decoded_.end()) {
        ++misses_;
        return nullptr;
    }
    ++hits_;
    order_.splice(order_.begin(), order_, it->second.second);
    return &it->second.first;
}

void InterpolationCache::store_decoded(const InterpEndpoint& a, const InterpEndpoint& b, const InterpChoice& c,
                                       float alpha, Motion m) {
    DecodedKey key{a.key(), b.key(), c, quantise_alpha(alpha)};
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
