// sentences.h: natural-language descriptions made from the Bandai Namco (content, style) labels.
//
// Used by training (one random sentence per clip per epoch, as TEMOS picks one annotation per motion
// per epoch), by the evaluation (test sentences and the held-out phrasings) and by the GloVe
// vocabulary builder (every word training can produce must be in the bundle). Torch-free.
//
// A sentence is  subject(style) + predicate(content) [+ adverb(style)], e.g. "an elderly person
// walks forward slowly". Every content and style has several TRAINING phrasings and, separately, a
// few HELD-OUT phrasings (different words and constructions) that training never sees: the
// evaluation generates from them to measure whether the model generalises beyond the templates.
//
// Left/right: mirror_content() maps walk-left <-> walk-right, walk-turn-left <-> walk-turn-right,
// wave-left-hand <-> wave-right-hand, raise-up-left-hand <-> raise-up-right-hand; swap_left_right()
// swaps the words "left" and "right" in a text. The phrasings are written so that
// swap_left_right(a sentence of content c) is a sentence of mirror_content(c) (tested).
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "model/glove.h"  // split_words

namespace tv {

enum class PhrasingSet {
    kTrain,    // what training samples from
    kHeldOut,  // never seen in training; evaluation only
};

// All content labels the phrasing tables know (the union of both Bandai Namco datasets, without the
// "dataset-N_" prefix), sorted; and all style labels.
const std::vector<std::string>& known_contents();
const std::vector<std::string>& known_styles();

// The label with its "dataset-N_" prefix removed ("dataset-2_walk" -> "walk").
std::string strip_dataset_prefix(const std::string& label);

// The left/right counterpart of a content label (itself when it has no side).
std::string mirror_content(const std::string& content);

// Swaps the whole words "left" <-> "right" (case kept for a leading capital). Other text unchanged.
std::string swap_left_right(const std::string& text);

// One random sentence for (content, style) from the given phrasing set, lower case, no final period.
// Throws std::invalid_argument for an unknown content or style.
std::string random_sentence(const std::string& content, const std::string& style, PhrasingSet set,
                            std::mt19937_64& rng);

// Every sentence the set can produce for (content, style), sorted and unique (for tests and for
// collecting vocabulary).
std::vector<std::string> all_sentences(const std::string& content, const std::string& style, PhrasingSet set);

// Every distinct word (lower case, as tv::split_words of model/glove.h would produce) that any sentence of the
// given sets can contain, sorted. The GloVe vocabulary builder keeps the words of both sets; the window
// marks words outside the training set's.
std::vector<std::string> sentence_vocabulary(const std::vector<PhrasingSet>& sets);

// The verb phrases of a content ("walks forward", ...) in one set, in table order.
const std::vector<std::string>& verb_phrases(const std::string& content, PhrasingSet set);

// The sentence that names a content in the window's latent map and example list: "a person " and its
// first training phrasing ("a person walks forward").
std::string reference_sentence(const std::string& content);

// Word dropout for training (TrainOptions::word_dropout): each word id is dropped with probability p;
// the kept ones stay in order, and one random word survives when all would be dropped.
std::vector<int> drop_words(const std::vector<int>& ids, double p, std::mt19937_64& rng);

}  // namespace tv
