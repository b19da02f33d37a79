// interpolation_cache.h: what makes the interpolation slider live. Each endpoint (a text or a motion
// file) is encoded once and its distribution kept; decoded motions are memoised per slider position,
// so dragging back over a position already seen costs nothing and only new positions reach the
// decoder. Plain C++: the GUI fills it from the worker thread's results, the tests fill it by hand.
#pragma once

#include <list>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <utility>

#include "model/temos.h"
#include "motion/motion.h"

namespace tv {

// The memo key of an end: texts by their normalised form ("A person walks" == "a person walks "),
// files by path, motions in memory by label.
std::string endpoint_key(const LatentEndpoint& e);
// True when there is nothing to encode (no text, no file, no motion).
bool endpoint_empty(const LatentEndpoint& e);

class InterpolationCache {
public:
    explicit InterpolationCache(size_t max_decoded = 96) : max_decoded_(max_decoded) {}

    // Endpoint encodings, keyed by endpoint_key(). Encodings depend on the model only, so
    // they stay valid until clear() (called when the model changes).
    const LatentGaussian* find_encoding(const LatentEndpoint& e) const;
    void store_encoding(const LatentEndpoint& e, LatentGaussian d);
    int encodings() const { return static_cast<int>(encodings_.size()); }

    // Alpha is quantised to 1/1000 for the memo: finer slider moves than that decode the same motion.
    // Everything of the options but `steps` is part of the key (InterpolationOptions::operator<).
    static int quantise_alpha(double alpha);

    const Motion* find_decoded(const LatentEndpoint& a, const LatentEndpoint& b, const InterpolationOptions& o, double alpha);
    void store_decoded(const LatentEndpoint& a, const LatentEndpoint& b, const InterpolationOptions& o, double alpha, Motion m);
    int decoded() const { return static_cast<int>(decoded_.size()); }

    int hits() const { return hits_; }
    int misses() const { return misses_; }
    void clear();

private:
    using DecodedKey = std::tuple<std::string, std::string, InterpolationOptions, int>;
    std::map<std::string, LatentGaussian> encodings_;
    // LRU over decoded motions: the list holds keys most recent first, the map points into it.
    std::list<DecodedKey> order_;
    std::map<DecodedKey, std::pair<Motion, std::list<DecodedKey>::iterator>> decoded_;
    size_t max_decoded_;
    int hits_ = 0;
    int misses_ = 0;
};

}  // namespace tv
