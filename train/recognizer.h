// recognizer.h: a small action recogniser for the Bandai content labels (torch-free API).
//
// Used by the evaluation (train/eval.h) to measure semantic correctness: does a motion generated
// from "a person waves the left hand" look like wave-left-hand to a classifier trained on REAL
// motions? Trained in C++ on the TRAIN split (originals and left/right mirrors with mirrored labels)
// in well under a minute.
//
// Network: the TEMOS features (normalised with the dataset's train statistics), three 1-D
// convolutions over time (64 -> 128 -> 128 -> 128 channels, kernel 5, ReLU, the 2nd and 3rd with
// stride 2), a mean over the valid frames, dropout 0.2, a linear layer to the classes. Adam lr 1e-3,
// batch 64, a fixed number of epochs, deterministic for a seed.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "train/dataset.h"

namespace tv {

struct RecognizerOptions {
    int epochs = 15;
    int batch = 64;
    double lr = 1e-3;
    uint64_t seed = 7;
    int threads = 2;
};

class ActionRecognizer {
public:
    // Trains on ds's TRAIN clips (and their mirrors). Labels: ds.contents().
    static ActionRecognizer train(const MotionDataset& ds, const RecognizerOptions& options,
                                  const std::function<void(const std::string&)>& log = {});
    ActionRecognizer(ActionRecognizer&&) noexcept;
    ActionRecognizer& operator=(ActionRecognizer&&) noexcept;
    ~ActionRecognizer();

    const std::vector<std::string>& labels() const;
    // Index into labels() of the content label, or -1 when unknown.
    int label_index(const std::string& content) const;
    // Predicted label indices of unnormalised feature sequences (batched internally).
    std::vector<int> classify(const std::vector<const Features*>& sequences) const;
    double train_seconds() const;

private:
    struct Impl;
    explicit ActionRecognizer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace tv
