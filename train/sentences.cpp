// sentences.cpp: the phrasing tables behind sentences.h.
//
// Right-side contents are not written out: their phrasings are the left-side ones with "left" and
// "right" swapped, which is what makes mirror augmentation consistent by construction.
#include "train/sentences.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <stdexcept>

namespace tv {
namespace {

struct Phrasings {
    std::vector<std::string> train;
    std::vector<std::string> held_out;
};

// Verb phrases in the third person singular, completing "a person ...".
const std::map<std::string, Phrasings>& content_table() {
    static const std::map<std::string, Phrasings> table = [] {
        std::map<std::string, Phrasings> t;
        // Training phrasings vary the verb form ("walks", "is walking") and share the direction words
        // between contents ("straight ahead" is said of walks, sprints and punches), so that the text
        // encoder has to read the verb. Each held-out verb phrase keeps a word no training sentence
        // uses (tested), and none is a training phrase with one word swapped ("walks ahead" is not
        // trained, as "strolls ahead" is held out), so they still measure generalisation to new words.
        // The later phrasings of each list (from "marches forward" on for walks) widen the verbs an
        // annotator might use, so that the encoder learns a region of GloVe space per action rather
        // than a few points; none uses a word of the held-out set (tested), and subjects and adverbs
        // were widened the same way.
        t["walk"] = {{"walks forward", "is walking forward", "walks straight ahead", "takes a few steps forward",
                      "walks forwards", "walks", "is walking", "walks in a straight line",
                      "walks a few steps", "goes for a short walk", "steps forward",
                      "marches forward", "strides forward", "ambles along", "paces forward", "walks across the room",
                      "advances with a few steps"},
                     {"strolls ahead", "moves forward on foot"}};
        t["walk-back"] = {{"walks backwards", "is walking backward", "steps backwards", "walks back",
                           "walks backward", "is walking backwards", "takes a few steps back", "steps back",
                           "walks in reverse", "backs up",
                           "backs away", "goes backwards", "heads backward", "paces backwards", "walks backward across the room"},
                          {"moves backward step by step", "retreats without turning around"}};
        t["walk-left"] = {{"walks to the left", "walks sideways to the left", "steps sideways to the left",
                           "is walking toward the left", "steps to the left",
                           "is walking to the left", "walks sideways toward the left", "takes steps to the left",
                           "shuffles sideways to the left",
                           "goes sideways to the left", "slides sideways to the left", "crosses sideways to the left",
                           "strides sideways to the left", "edges sideways to the left"},
                          {"moves sideways in the left direction", "sidesteps left"}};
        t["walk-turn-left"] = {{"walks and turns left", "walks forward and turns to the left",
                                "turns left while walking", "walks in a curve to the left",
                                "walks and turns to the left", "is walking and turning left",
                                "curves to the left while walking", "walks around a corner to the left",
                                "walks and veers left",
                                "walks forward and swerves to the left", "walks in an arc to the left",
                                "walks and heads off to the left", "walks and bears left",
                                "walks and swings around to the left"},
                               {"makes a left turn as they walk", "walks then changes direction to the left"}};
        t["run"] = {{"runs forward", "is running", "jogs forward", "runs ahead", "runs", "is running forward",
                     "jogs", "runs in a straight line", "goes for a run", "jogs ahead", "runs forwards",
                     "hurries forward", "is running ahead", "trots forward", "runs along", "lopes forward",
                     "runs across the room", "breaks into a run"},
                    {"is jogging straight ahead", "goes forward at a running pace"}};
        t["dash"] = {{"sprints forward", "dashes forward", "runs very fast", "sprints", "is sprinting",
                      "sprints ahead", "dashes ahead", "sprints straight ahead", "runs quickly forward",
                      "is dashing forward",
                      "bolts forward", "charges forward", "runs flat out", "sprints across the room", "bolts ahead",
                      "runs extremely fast"},
                     {"races ahead at full speed", "rushes forward as fast as possible"}};
        t["bow"] = {{"bows", "bows politely", "takes a bow", "bends forward in a bow", "is bowing", "bows down",
                     "bows forward", "gives a bow", "bows to someone",
                     "does a bow", "bends over in a bow", "bows in thanks", "leans forward into a bow"},
                    {"makes a respectful bow", "greets with a deep bow"}};
        t["bye"] = {{"waves goodbye", "says goodbye with a wave of the hand", "waves a hand to say bye",
                     "waves bye", "is waving goodbye", "says bye with a hand", "waves a hand goodbye",
                     "waves to say goodbye", "waves goodbye to someone", "says goodbye and waves", "gives a goodbye wave"},
                    {"bids farewell with a hand wave"}};
        t["byebye"] = {{"waves goodbye repeatedly", "waves bye bye with big movements", "keeps waving goodbye",
                        "waves bye bye", "is waving goodbye over and over", "waves goodbye many times",
                        "keeps waving bye bye", "waves goodbye continuously", "waves goodbye for a long time",
                        "waves bye bye many times"},
                       {"waves farewell again and again"}};
        t["guide"] = {{"shows the way with an arm gesture", "guides someone with the hand",
                       "points the way with an open hand", "shows someone the way", "guides someone",
                       "gestures the way with the arm",
                       "leads someone with the hand", "ushers someone forward", "indicates the way with the arm",
                       "points out the way"},
                      {"directs somebody with a sweep of the arm"}};
        t["call"] = {{"calls someone over", "beckons someone to come closer", "calls out and waves someone over",
                      "calls to someone", "waves someone closer", "gestures someone to come over",
                      "waves someone in", "motions someone to come closer", "beckons to someone"},
                     {"summons somebody with a hand gesture"}};
        t["respond"] = {{"responds to someone", "answers someone with a gesture", "replies with a gesture",
                         "gestures in reply", "responds with a gesture",
                         "answers someone", "replies to someone with the hands", "gives a reply with a gesture"},
                        {"reacts to a question"}};
        t["punch"] = {{"punches", "throws a punch", "punches forward", "punches with the fist", "is punching",
                       "does a punch", "punches straight ahead",
                       "throws a straight punch", "lands a punch", "punches hard", "throws a fist forward"},
                      {"strikes with a fist", "hits forward with a jab"}};
        t["kick"] = {{"kicks", "kicks forward", "kicks with one leg", "does a kick", "is kicking",
                      "kicks out with a leg", "does a forward kick",
                      "does a front kick", "kicks a leg out", "lifts a leg and kicks", "kicks high",
                      "swings a leg in a kick"},
                     {"strikes with the foot", "delivers a kick"}};
        t["slash"] = {{"slashes with a sword", "swings a sword", "slashes", "is slashing with a sword",
                       "swings a sword down", "attacks with a sword",
                       "chops with a sword", "slices with a sword", "hacks with a sword", "brandishes a sword"},
                      {"cuts with a blade", "strikes with a katana"}};
        t["dance-short"] = {{"dances", "is dancing", "does a short dance", "dances a little", "does a little dance",
                             "is dancing a bit",
                             "dances around", "does a few dance steps", "dances to some music"},
                            {"performs a brief dance routine"}};
        t["wave-both-hands"] = {{"waves both hands", "waves with both hands", "waves both arms",
                                 "is waving both hands", "waves with both arms", "waves both hands above the head",
                                 "waves both hands side to side", "waves both arms back and forth",
                                 "gives a wave with both hands", "swings both arms from side to side"},
                                {"greets with both hands waving", "shakes both hands in the air"}};
        t["wave-left-hand"] = {{"waves the left hand", "waves with the left hand", "waves using the left arm",
                                "is waving the left hand", "waves the left arm", "waves the left hand back and forth",
                                "waves the left hand side to side", "gives a wave with the left hand",
                                "waves hello with the left hand", "swings the left hand back and forth"},
                               {"greets with the left hand", "signals with the left hand"}};
        t["raise-up-both-hands"] = {{"raises both hands", "raises both arms up", "lifts both hands up",
                                     "is raising both hands", "raises both hands up", "lifts both arms",
                                     "raises both arms above the head",
                                     "raises both arms high", "lifts both hands high", "reaches up with both arms",
                                     "throws both hands up"},
                                    {"puts both hands up in the air", "holds both arms overhead"}};
        t["raise-up-left-hand"] = {{"raises the left hand", "lifts the left arm up", "raises the left arm",
                                    "is raising the left hand", "lifts the left hand", "raises the left hand up",
                                    "lifts the left arm above the head",
                                    "raises the left hand high", "reaches up with the left hand", "lifts the left hand high",
                                    "sticks the left hand up"},
                                   {"puts the left hand up in the air", "holds the left arm overhead"}};
        // Right-side contents: the left ones mirrored.
        for (const char* left : {"walk-left", "walk-turn-left", "wave-left-hand", "raise-up-left-hand"}) {
            Phrasings p = t[left];
            for (auto& s : p.train) s = swap_left_right(s);
            for (auto& s : p.held_out) s = swap_left_right(s);
            t[mirror_content(left)] = p;
        }
        return t;
    }();
    return table;
}

// Per style: subjects that carry the style ("an elderly person"), and adverbial phrases for a neutral
// subject ("a person walks forward slowly").
struct StylePhrasings {
    std::vector<std::string> subjects, adverbs;             // training
    std::vector<std::string> held_subjects, held_adverbs;   // evaluation only
};

const std::vector<std::string> kNeutralSubjects = {"a person", "someone", "a man", "a woman", "the person"};
const std::vector<std::string> kHeldNeutralSubjects = {"an individual", "somebody"};

const std::map<std::string, StylePhrasings>& style_table() {
    static const std::map<std::string, StylePhrasings> table = [] {
        std::map<std::string, StylePhrasings> t;
        t["normal"] = {kNeutralSubjects, {}, kHeldNeutralSubjects, {}};
        t["happy"] = {{"a happy person", "a cheerful man", "a happy woman", "a cheery person"}, {"happily", "cheerfully", "merrily"},
                      {"a joyful person"}, {"joyfully"}};
        t["sad"] = {{"a sad person", "an unhappy man", "a sad woman", "a depressed person"}, {"sadly", "unhappily"},
                    {"a gloomy person"}, {"sorrowfully"}};
        t["angry"] = {{"an angry person", "an angry man", "an irritated man", "an enraged person"}, {"angrily", "irritably"}, {"a furious person"}, {"furiously"}};
        t["proud"] = {{"a proud person", "a proud man", "a vain man", "a pompous person"}, {"proudly", "pompously"}, {"an arrogant person"}, {"haughtily"}};
        t["not-confident"] = {{"an insecure person", "a shy person", "a timid man", "an anxious person", "a hesitant man"},
                              {"timidly", "shyly", "hesitantly"},
                              {"a nervous person"}, {"nervously"}};
        t["masculinity"] = {{"a masculine man", "a manly person", "a strong man", "a tough man"}, {"in a masculine way", "in a tough way"},
                            {"a macho man"}, {"in a manly way"}};
        t["masculine"] = t["masculinity"];
        t["feminine"] = {{"a feminine woman", "a graceful woman", "a girly woman"}, {"in a feminine way", "gracefully", "daintily"},
                         {"a ladylike woman"}, {"elegantly"}};
        t["childish"] = {{"a child", "a childish person", "a little kid", "a small child"}, {"playfully", "like a child", "childishly"},
                         {"a young kid"}, {"like a little boy"}};
        t["youthful"] = {{"a young person", "a youthful man", "a teenager", "a young woman"}, {"in a youthful way", "youthfully"},
                         {"a youngster"}, {"like a young man"}};
        t["old"] = {{"an old man", "an elderly person", "an old woman", "a senior", "an old lady"}, {"slowly", "stiffly"},
                    {"an aged person", "a grandpa"}, {"feebly"}};
        t["elderly"] = t["old"];
        t["tired"] = {{"a tired person", "an exhausted man", "a tired man", "a sleepy person"}, {"wearily", "tiredly", "sleepily"},
                      {"a weary person", "a fatigued person"}, {"sluggishly"}};
        t["exhausted"] = t["tired"];
        t["active"] = {{"an energetic person", "an active man", "a lively person", "an athletic person"},
                       {"energetically", "vigorously", "with energy"},
                       {"a dynamic person"}, {"briskly"}};
        t["musical"] = {{"a performer", "a stage actor", "a theater performer"}, {"theatrically", "like in a musical", "with a flourish"},
                        {"an actor on stage"}, {"dramatically"}};
        t["giant"] = {{"a giant", "a huge heavy man", "a big heavy person", "a massive man"}, {"heavily", "ponderously"},
                      {"a gigantic person"}, {"like a giant"}};
        t["chimpira"] = {{"a thug", "a delinquent", "a punk", "a bully"}, {"in a swaggering way", "like a thug", "like a bully"},
                         {"a hoodlum"}, {"like a gangster"}};
        return t;
    }();
    return table;
}

const Phrasings& content_phrasings(const std::string& content) {
    const auto it = content_table().find(content);
    if (it == content_table().end()) throw std::invalid_argument("unknown motion content label '" + content + "'");
    return it->second;
}

const StylePhrasings& style_phrasings(const std::string& style) {
    const auto it = style_table().find(style);
    if (it == style_table().end()) throw std::invalid_argument("unknown motion style label '" + style + "'");
    return it->second;
}

template <class T>
const T& pick(const std::vector<T>& v, std::mt19937_64& rng) {
    return v[std::uniform_int_distribution<size_t>(0, v.size() - 1)(rng)];
}


template <class Table>
std::vector<std::string> labels_of(const Table& table) {
    std::vector<std::string> out;
    for (const auto& [label, _] : table) out.push_back(label);
    return out;
}

}  // namespace

const std::vector<std::string>& known_contents() {
    static const std::vector<std::string> v = labels_of(content_table());
    return v;
}

const std::vector<std::string>& known_styles() {
    static const std::vector<std::string> v = labels_of(style_table());
    return v;
}

std::string strip_dataset_prefix(const std::string& label) {
    if (label.rfind("dataset-", 0) == 0) {
        const size_t u = label.find('_');
        if (u != std::string::npos) return label.substr(u + 1);
    }
    return label;
}

std::string mirror_content(const std::string& content) {
    // Swap the side word inside the hyphenated label.
    std::string out = content;
    const auto replace_token = [&](const std::string& from, const std::string& to) {
        const size_t p = content.find(from);
        if (p == std::string::npos) return false;
        const bool starts = p == 0 || content[p - 1] == '-';
        const bool ends = p + from.size() == content.size() || content[p + from.size()] == '-';
        if (!starts || !ends) return false;
        out = content.substr(0, p) + to + content.substr(p + from.size());
        return true;
    };
    if (!replace_token("left", "right")) replace_token("right", "left");
    return out;
}

std::string swap_left_right(const std::string& text) {
    std::string out;
    size_t i = 0;
    while (i < text.size()) {
        if (!is_word_byte(static_cast<unsigned char>(text[i]))) {
            out += text[i++];
            continue;
        }
        size_t j = i;
        while (j < text.size() && is_word_byte(static_cast<unsigned char>(text[j]))) ++j;
        std::string word = text.substr(i, j - i);
        std::string lower = word;
        for (auto& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        std::string repl;
        if (lower == "left") repl = "right";
        if (lower == "right") repl = "left";
        if (!repl.empty()) {
            if (word == "LEFT" || word == "RIGHT") {
                for (auto& c : repl) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
            } else if (std::isupper(static_cast<unsigned char>(word[0]))) {
                repl[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(repl[0])));
            }
            word = repl;
        }
        out += word;
        i = j;
    }
    return out;
}

namespace {

// The three sentence forms: styled subject + predicate; neutral subject + predicate + adverb;
// styled subject + predicate + adverb. "normal" has no adverbs, so only the first form applies.
std::string compose(const std::string& subject, const std::string& predicate, const std::string& adverb) {
    return adverb.empty() ? subject + " " + predicate : subject + " " + predicate + " " + adverb;
}

}  // namespace

std::string random_sentence(const std::string& content, const std::string& style, PhrasingSet set,
                            std::mt19937_64& rng) {
    const Phrasings& c = content_phrasings(content);
    const StylePhrasings& s = style_phrasings(style);
    const bool train = set == PhrasingSet::kTrain;
    const auto& predicates = train ? c.train : c.held_out;
    const auto& subjects = train ? s.subjects : s.held_subjects;
    const auto& adverbs = train ? s.adverbs : s.held_adverbs;
    const auto& neutral = train ? kNeutralSubjects : kHeldNeutralSubjects;
    const std::string& predicate = pick(predicates, rng);
    if (adverbs.empty()) return compose(pick(subjects, rng), predicate, "");
    switch (std::uniform_int_distribution<int>(0, 2)(rng)) {
        case 0: return compose(pick(subjects, rng), predicate, "");
        case 1: return compose(pick(neutral, rng), predicate, pick(adverbs, rng));
        default: return compose(pick(subjects, rng), predicate, pick(adverbs, rng));
    }
}

std::vector<std::string> all_sentences(const std::string& content, const std::string& style, PhrasingSet set) {
    const Phrasings& c = content_phrasings(content);
    const StylePhrasings& s = style_phrasings(style);
    const bool train = set == PhrasingSet::kTrain;
    const auto& predicates = train ? c.train : c.held_out;
    const auto& subjects = train ? s.subjects : s.held_subjects;
    const auto& adverbs = train ? s.adverbs : s.held_adverbs;
    const auto& neutral = train ? kNeutralSubjects : kHeldNeutralSubjects;
    std::set<std::string> out;
    for (const auto& p : predicates) {
        for (const auto& subj : subjects) out.insert(compose(subj, p, ""));
        for (const auto& a : adverbs) {
            for (const auto& subj : neutral) out.insert(compose(subj, p, a));
            for (const auto& subj : subjects) out.insert(compose(subj, p, a));
        }
    }
    return {out.begin(), out.end()};
}

std::vector<std::string> sentence_vocabulary(const std::vector<PhrasingSet>& sets) {
    std::set<std::string> words;
    for (const auto& c : known_contents())
        for (const auto& s : known_styles())
            for (PhrasingSet set : sets)
                for (const auto& sentence : all_sentences(c, s, set))
                    for (auto& w : split_words(sentence)) words.insert(w);
    return {words.begin(), words.end()};
}

const std::vector<std::string>& verb_phrases(const std::string& content, PhrasingSet set) {
    const Phrasings& c = content_phrasings(content);
    return set == PhrasingSet::kTrain ? c.train : c.held_out;
}

std::string reference_sentence(const std::string& content) {
    return compose("a person", content_phrasings(content).train.front(), "");
}

std::vector<int> drop_words(const std::vector<int>& ids, double p, std::mt19937_64& rng) {
    if (p <= 0 || ids.size() < 2) return ids;
    std::bernoulli_distribution keep(1.0 - p);
    std::vector<int> kept;
    for (int id : ids)
        if (keep(rng)) kept.push_back(id);
    if (kept.empty()) kept.push_back(ids[std::uniform_int_distribution<size_t>(0, ids.size() - 1)(rng)]);
    return kept;
}

}  // namespace tv
