// Differential test of the C++ tokenizer against a straightforward Python transcription of BERT's
// uncased tokenizer built on Python's own `unicodedata` (the database BERT's reference code uses),
// over every KIT sentence and thousands of seeded random strings that mix scripts, accents,
// combining marks, CJK, Hangul, punctuation, exotic whitespace, control, private-use and
// unassigned code points. This checks the generated Unicode tables and the whole pipeline
// character by character. Needs /usr/bin/python3 (no torch); skips when it is absent.
//
// Lower-casing is per character in the transcription, as the Rust tokenizer behind
// AutoTokenizer("distilbert-base-uncased") does (Python's str.lower would turn a word-final
// capital sigma into the final form, which the Rust tokenizer does not).
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/tokenizer.h"
#include "motion/file_io.h"
#include "tests/test_support.h"

namespace {

const char* kReference = R"PY(
import json, sys, unicodedata

def is_control(c):
    return c not in "\t\n\r" and unicodedata.category(c).startswith("C")

def is_whitespace(c):
    return c in " \t\n\r" or unicodedata.category(c) == "Zs"

def is_punctuation(c):
    cp = ord(c)
    return (33 <= cp <= 47 or 58 <= cp <= 64 or 91 <= cp <= 96 or 123 <= cp <= 126
            or unicodedata.category(c).startswith("P"))

def is_cjk(cp):
    return (0x4E00 <= cp <= 0x9FFF or 0x3400 <= cp <= 0x4DBF or 0x20000 <= cp <= 0x2A6DF
            or 0x2A700 <= cp <= 0x2B73F or 0x2B740 <= cp <= 0x2B81F or 0x2B820 <= cp <= 0x2CEAF
            or 0xF900 <= cp <= 0xFAFF or 0x2F800 <= cp <= 0x2FA1F)

def basic_words(text):
    text = "".join(" " if is_whitespace(c) else c for c in text
                   if not (ord(c) == 0 or ord(c) == 0xFFFD or is_control(c)))
    text = "".join(" %s " % c if is_cjk(ord(c)) else c for c in text)
    words = []
    for token in text.split():
        token = "".join(c.lower() for c in token)
        token = "".join(c for c in unicodedata.normalize("NFD", token)
                        if unicodedata.category(c) != "Mn")
        current = ""
        for c in token:
            if is_punctuation(c):
                if current:
                    words.append(current)
                current = ""
                words.append(c)
            else:
                current += c
        if current:
            words.append(current)
    return words

def wordpiece(word, vocab):
    if len(word) > 100:
        return ["[UNK]"]
    pieces, start = [], 0
    while start < len(word):
        end, found = len(word), None
        while start < end:
            piece = ("##" if start > 0 else "") + word[start:end]
            if piece in vocab:
                found = piece
                break
            end -= 1
        if found is None:
            return ["[UNK]"]
        pieces.append(found)
        start = end
    return pieces

texts_path, vocab_path, out_path = sys.argv[1:4]
with open(vocab_path, encoding="utf-8") as f:
    vocab = set(line.rstrip("\n") for line in f)
with open(texts_path, encoding="utf-8") as f:
    texts = json.load(f)
out = []
for t in texts:
    words = basic_words(t)
    out.append({"words": words, "tokens": [p for w in words for p in wordpiece(w, vocab)]})
with open(out_path, "w", encoding="utf-8") as f:
    json.dump(out, f, ensure_ascii=False)
)PY";

void append_utf8(char32_t c, std::string& s) {
    if (c < 0x80) {
        s += static_cast<char>(c);
    } else if (c < 0x800) {
        s += static_cast<char>(0xC0 | (c >> 6));
        s += static_cast<char>(0x80 | (c & 0x3F));
    } else if (c < 0x10000) {
        s += static_cast<char>(0xE0 | (c >> 12));
        s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
        s += static_cast<char>(0x80 | (c & 0x3F));
    } else {
        s += static_cast<char>(0xF0 | (c >> 18));
        s += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
        s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
        s += static_cast<char>(0x80 | (c & 0x3F));
    }
}

// Seeded random texts: words and single characters drawn from ranges that matter to BERT.
std::vector<std::string> random_texts(int count) {
    std::mt19937 rng(20221023);
    const std::vector<std::string> words = {"a", "person", "walks", "forward", "counter-clockwise",
                                            "don't", "90degrees", "approximatly", "handstand", "the"};
    const std::vector<std::pair<char32_t, char32_t>> ranges = {
        {0x20, 0x7E},       {0x00, 0x1F},     {0x7F, 0xBF},     {0xC0, 0x24F},   // ASCII, C0/C1, Latin
        {0x250, 0x2FF},     {0x300, 0x36F},   {0x370, 0x3FF},   {0x400, 0x52F},  // IPA, marks, Greek, Cyrillic
        {0x590, 0x6FF},     {0x900, 0x97F},   {0xE00, 0xE7F},   {0x1100, 0x11FF}, // Hebrew, Arabic, Devanagari, Thai, jamo
        {0x1E00, 0x1FFF},   {0x2000, 0x206F}, {0x20A0, 0x20CF}, {0x2100, 0x214F}, // Latin ext. add., Greek ext., punct., symbols
        {0x2E00, 0x2E7F},   {0x3000, 0x30FF}, {0x3400, 0x4DBF}, {0x4E00, 0x9FFF}, // sup. punct., CJK punct./kana, CJK
        {0xAC00, 0xD7A3},   {0xE000, 0xE0FF}, {0xF900, 0xFAFF}, {0xFB00, 0xFDFF}, // Hangul, private use, CJK compat, ligatures
        {0xFE00, 0xFFFF},   {0x10000, 0x1FFFF}, {0x1F300, 0x1FAFF}, {0x20000, 0x2FFFF}, // variation sel., specials, SMP, emoji, SIP
        {0xE0000, 0xE01FF}, {0x30000, 0x10FFFF}};
    std::vector<std::string> texts;
    for (int i = 0; i < count; ++i) {
        std::string t;
        const int parts = 1 + static_cast<int>(rng() % 12);
        for (int p = 0; p < parts; ++p) {
            const unsigned r = rng() % 10;
            if (r < 3) {
                t += words[rng() % words.size()];
            } else if (r < 4) {
                t += ' ';
            } else {
                const auto& range = ranges[rng() % ranges.size()];
                char32_t c = range.first + static_cast<char32_t>(rng() % (range.second - range.first + 1));
                if (c >= 0xD800 && c <= 0xDFFF) c = 'x';
                append_utf8(c, t);
            }
        }
        texts.push_back(t);
    }
    // Every precomposed letter of Latin-1 Supplement and Latin Extended-A/B, upper and lower case.
    for (char32_t c = 0xC0; c <= 0x24F; c += 8) {
        std::string t = "x";
        for (char32_t k = c; k < c + 8 && k <= 0x24F; ++k) append_utf8(k, t);
        texts.push_back(t);
    }
    // Word-internal combining marks, stacked marks, Vietnamese.
    texts.push_back("cafe\xCC\x81 na\xCC\x88\xCC\x81ive Vi\xE1\xBB\x87t Nam \xE1\xBB\xB8");
    return texts;
}

TEST(TokenizerReference, MatchesPythonTranscriptionOfBert) {
    const std::string data = tv::test::shared_data_dir();
    TV_REQUIRE_DATA(data, "shared data (BERT vocab, KIT annotations)");
    if (tv::test::run_command("/usr/bin/python3 -c 'import unicodedata'") != 0)
        GTEST_SKIP() << "skipped: /usr/bin/python3 not available";
    const std::string vocab = data + "/fixtures/bert/vocab.txt";
    const auto tok = tv::WordPieceTokenizer::from_vocab_file(vocab);

    std::vector<std::string> texts = random_texts(5000);
    const auto annotations =
        nlohmann::json::parse(tv::read_file(data + "/fixtures/kit-ml/annotations-tmr.json"));
    for (const auto& entry : annotations.items())
        for (const auto& a : entry.value()["annotations"]) texts.push_back(a["text"].get<std::string>());

    const std::string dir = tv::test::make_temp_dir("reference");
    tv::write_file_atomically(dir + "/reference.py", kReference);
    tv::write_file_atomically(dir + "/texts.json", nlohmann::json(texts).dump());
    std::string out;
    ASSERT_EQ(tv::test::run_command("/usr/bin/python3 " + dir + "/reference.py " + dir + "/texts.json " +
                                        vocab + " " + dir + "/expected.json",
                                    &out),
              0)
        << out;
    const auto expected = nlohmann::json::parse(tv::read_file(dir + "/expected.json"));
    ASSERT_EQ(expected.size(), texts.size());
    int mismatches = 0;
    std::size_t pieces = 0;
    for (std::size_t i = 0; i < texts.size() && mismatches < 10; ++i) {
        const auto words = tok.basic_words(texts[i]);
        const auto tokens = tok.tokens(texts[i]);
        pieces += tokens.size();
        const bool ok = words == expected[i]["words"].get<std::vector<std::string>>() &&
                        tokens == expected[i]["tokens"].get<std::vector<std::string>>();
        if (!ok) {
            ++mismatches;
            ADD_FAILURE() << "text #" << i << " " << nlohmann::json(texts[i]).dump() << "\n  C++:    "
                          << nlohmann::json(words).dump() << "\n  Python: " << expected[i]["words"].dump();
        }
    }
    EXPECT_EQ(mismatches, 0);
    EXPECT_GT(pieces, 100000u);
}

}  // namespace
