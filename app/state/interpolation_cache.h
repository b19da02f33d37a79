// interpolation_cache.h: what makes the interpolation slider live. Each endpoint (a text or a motion
// file) is encoded once and its distribution kept; decoded motions are memoised per slider position,
// so dragging back over a position already seen costs nothing and only new positions reach the
// decoder. Plain C++: the GUI fills it from the worker thread's results, the tests fill it by hand.
#pragma once

#include <list>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "app/state/latent_math.h"
#include "model/temos.h"
#include "motion/motion.h"

namespace tv {

// One end of an interpolation: a sentence or an imported motion file.
struct InterpEndpoint {
    bool is_file = false;
    std::string value;  // the text, or the file path

    // Cache key: texts compare by their normalised form ("A person walks" == "a person walks ").
    std::string key() const;
    bool empty() const;
};

// Everything besides the endpoints that decides the decoded motion.
struct InterpChoice {
    InterpMethod method = InterpMethod::kLinear;
    InterpLatent latent = InterpLatent::kMean;
    float fact = 1.0f;
    long long seed = 0;  // eps of the shared-eps mode
    int frames = kTemosDefaultFrames;  // decoded length at 12.5 fps, the CLI's default too
    bool operator<(const InterpChoice& o) const;
};

class InterpolationCache {
public:
    explicit InterpolationCache(size_t max_decoded = 96) : max_decoded_(max_decoded) {}

    // Endpoint encodings, keyed by InterpEndpoint::key(). Encodings depend on the model only, so
    // they stay valid until clear() (called when the model changes).
    const LatentDistribution* find_encoding(const InterpEndpoint& e) const;
    void store_encoding(const InterpEndpoint& e, LatentDistribution d);
    int encodings() const { return static_cast<int>(encodings_.size()); }

    // Alpha is quantised to 1/1000 for the memo: finer slider moves than that decode the same motion.
    static int quantise_alpha(float alpha);

    const Motion* find_decoded(const InterpEndpoint& a, const InterpEndpoint& b, const InterpChoice& c, float alpha);
    void store_decoded(const InterpEndpoint& a, const InterpEndpoint& b, const InterpChoice& c, float alpha, Motion m);
    int decoded() const { return static_cast<int>(decoded_.size()); }

    int hits() const { return hits_; }
    int misses() const { return misses_; }
    void clear();

private:
    using DecodedKey = std::tuple<std::string, std::string, InterpChoice, int>;
    std::map<std::string, LatentDistribution> encodings_;
    // LRU over decoded motions: the list holds keys most recent first, the map points into it.
    std::list<DecodedKey> order_;
    std::map<DecodedKey, std::pair<Motion, std::list<DecodedKey>::iterator>> decoded_;
    size_t max_decoded_;
    int hits_ = 0;
    int misses_ = 0;
};

}  // namespace tv
