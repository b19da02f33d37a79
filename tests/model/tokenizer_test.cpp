// Tests of the BERT uncased WordPiece tokenizer (model/tokenizer.h).
//
// The known tokenizations below were worked out BY HAND from vocab.txt (id = line number - 1; for
// every split, the longer candidates were looked up and are absent), not produced by this code.
// Sentences are from the KIT-ML annotations (annotations-tmr.json), typos included; the accent,
// CJK, control-character and emoji cases are KIT sentences with those characters added.
#include "model/tokenizer.h"

#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "motion/error.h"
#include "motion/file_io.h"
#include "tests/test_support.h"

namespace {

using tv::WordPieceTokenizer;

std::string vocab_path() {
    const std::string data = tv::test::shared_data_dir();
    return data.empty() ? "" : data + "/fixtures/bert/vocab.txt";
}

// A tiny vocabulary for the tests that do not need the real one.
WordPieceTokenizer tiny() {
    return WordPieceTokenizer::from_vocab_text(
        "[PAD]\n[UNK]\n[CLS]\n[SEP]\na\n##a\nwalk\n##s\nperson\n.\n,\ne\n##e\n", "tiny");
}

template <typename F>
std::string input_error_of(F&& f) {
    try {
        f();
    } catch (const tv::InputError& e) {
        return e.what();
    }
    return "(no InputError)";
}

struct Known {
    const char* text;
    std::vector<int> ids;
};

// [CLS] = 101, [SEP] = 102, [UNK] = 100.
const std::vector<Known> kKnown = {
    {"A person is walking forwards.", {101, 1037, 2711, 2003, 3788, 19390, 1012, 102}},
    {"A person walks 4 steps forward.", {101, 1037, 2711, 7365, 1018, 4084, 2830, 1012, 102}},
    // hyphen splits: counter - clockwise
    {"A person walks a full counter-clockwise circle.",
     {101, 1037, 2711, 7365, 1037, 2440, 4675, 1011, 22839, 4418, 1012, 102}},
    // apostrophe; "anothers" = another ##s
    {"a person shakes anothers person's hand with its right hand",
     {101, 1037, 2711, 10854, 2178, 2015, 2711, 1005, 1055, 2192, 2007, 2049, 2157, 2192, 102}},
    // brackets, slash, "don't" = don ' t
    {"A human performs a dance sequence (probably a specific one / which I don't know)",
     {101, 1037, 2529, 10438, 1037, 3153, 5537, 1006, 2763, 1037, 3563, 2028, 1013, 2029, 1045,
      2123, 1005, 1056, 2113, 1007, 102}},
    // typo "approximatly" = approx ##ima ##tly; digits glued to a unit: 50 ##cm
    {"A person walks a right sided circle, radius approximatly 50cm",
     {101, 1037, 2711, 7365, 1037, 2157, 11536, 4418, 1010, 12177, 22480, 9581, 14626, 2753, 27487,
      102}},
    // typo "quater" = qu ##ater
    {"human walks in a quater circle clockwise",
     {101, 2529, 7365, 1999, 1037, 24209, 24932, 4418, 22839, 102}},
    // double quotes; "wagging" = wa ##gging
    {"A human is wagging its arms like a \"chicken\"",
     {101, 1037, 2529, 2003, 11333, 12588, 2049, 2608, 2066, 1037, 1000, 7975, 1000, 102}},
    // typo "perfoms" = per ##fo ##ms
    {"The human perfoms a left turn", {101, 1996, 2529, 2566, 14876, 5244, 1037, 2187, 2735, 102}},
    // digits glued to a word: 90 ##de ##gree ##s
    {"A person walks 90degrees to the right",
     {101, 1037, 2711, 7365, 3938, 3207, 28637, 2015, 2000, 1996, 2157, 102}},
    {"A person makes a handstand.", {101, 1037, 2711, 3084, 1037, 2398, 5794, 2094, 1012, 102}},
    {"A person stomps down his right foot.",
     {101, 1037, 2711, 2358, 25377, 2015, 2091, 2010, 2157, 3329, 1012, 102}},
    // accents stripped (pérson -> person, très -> tres, naïvely -> naive ##ly), em dash is P*
    {"A pérson wálks forward, très élégant \xE2\x80\x94 naïvely!",
     {101, 1037, 2711, 7365, 2830, 1010, 24403, 11552, 1517, 15743, 2135, 999, 102}},
    // a word with no complete match is [UNK] as a whole (not "walk" + [UNK])
    {"A person walk\xF0\x9F\x98\x80", {101, 1037, 2711, 100, 102}},
    // upper-case accented Latin-1 / Latin Extended letters; dotted capital I; stroke letters kept
    {"\xC3\x80\xC3\x89\xC3\x8E\xC3\x95\xC3\x9C \xC3\x87\xC3\xA0 \xC3\xB1 \xC3\x9F \xC3\x98 "
     "\xC5\x93 \xC3\x86 \xC4\xB0stanbul \xC5\x81\xC3\xB3\x64\xC5\xBA",
     {101, 29347, 3695, 2226, 6187, 1050, 1096, 1100, 1107, 1097, 9960, 17814, 102}},
    // control characters dropped (BEL, zero-width space U+200B), tabs/newlines/NBSP are spaces,
    // CJK ideographs are words of their own (人 = 1756)
    {"  A\tperson\r\n\x07walks\xE2\x80\x8B \xC2\xA0\xE4\xBA\xBA""forward ",
     {101, 1037, 2711, 7365, 1756, 2830, 102}},
    // special-token spellings in the text are plain text
    {"[SEP]", {101, 1031, 19802, 1033, 102}},
    // Hangul syllables decompose into jamo (as NFD does): 한국 = ᄒ ##ᅡ ##ᆫ ##ᄀ ##ᅮ ##ᆨ
    {"\xED\x95\x9C\xEA\xB5\xAD", {101, 1469, 30006, 30021, 29991, 30014, 30020, 102}},
};

TEST(Tokenizer, KnownTokenizationsOfKitSentences) {
    const std::string path = vocab_path();
    TV_REQUIRE_DATA(path, "BERT vocab.txt");
    const auto tok = WordPieceTokenizer::from_vocab_file(path);
    for (const Known& k : kKnown) EXPECT_EQ(tok.encode(k.text), k.ids) << "text: " << k.text;
}

TEST(Tokenizer, RealVocabularyIdsAndPieces) {
    const std::string path = vocab_path();
    TV_REQUIRE_DATA(path, "BERT vocab.txt");
    const auto tok = WordPieceTokenizer::from_vocab_file(path);
    EXPECT_EQ(tok.vocab_size(), 30522u);
    EXPECT_EQ(tok.pad_id(), 0);
    EXPECT_EQ(tok.unk_id(), 100);
    EXPECT_EQ(tok.cls_id(), 101);
    EXPECT_EQ(tok.sep_id(), 102);
    EXPECT_EQ(tok.token_to_id("."), 1012);
    EXPECT_EQ(tok.token_to_id("a"), 1037);
    EXPECT_EQ(tok.token_to_id("the"), 1996);
    EXPECT_EQ(tok.token_to_id("person"), 2711);
    EXPECT_EQ(tok.token_to_id("forward"), 2830);
    EXPECT_EQ(tok.token_to_id("walk"), 3328);
    EXPECT_EQ(tok.token_to_id("no-such-token"), -1);
    EXPECT_EQ(tok.id_to_token(7365), "walks");
    EXPECT_THROW(tok.id_to_token(30522), std::out_of_range);
    EXPECT_EQ(tok.tokens("Don't stomp!"),
              (std::vector<std::string>{"don", "'", "t", "st", "##omp", "!"}));
    EXPECT_EQ(tok.basic_words("Don't stomp!"),
              (std::vector<std::string>{"don", "'", "t", "stomp", "!"}));
    EXPECT_EQ(tok.decode(tok.encode("A person stomps, approximatly.")),
              "a person stomps , approximatly .");
}

TEST(Tokenizer, PositionLimitRefusesInsteadOfTruncating) {
    const auto tok = tiny();
    std::string ok, over;
    for (int i = 0; i < 510; ++i) ok += "a ";
    over = ok + "a";
    EXPECT_EQ(tok.encode(ok).size(), 512u);
    const std::string msg = input_error_of([&] { tok.encode(over); });
    EXPECT_NE(msg.find("513 tokens"), std::string::npos) << msg;
    EXPECT_NE(msg.find("512"), std::string::npos) << msg;
    EXPECT_EQ(tok.tokens(over).size(), 511u); // tokens() has no limit: the GUI can show them
}

TEST(Tokenizer, WordsOverOneHundredCharactersAreUnknown) {
    const auto tok = tiny();
    const std::string hundred(100, 'a');
    const std::vector<std::string> pieces = tok.tokens(hundred);
    ASSERT_EQ(pieces.size(), 100u);
    EXPECT_EQ(pieces[0], "a");
    EXPECT_EQ(pieces[99], "##a");
    EXPECT_EQ(tok.tokens(hundred + "a"), std::vector<std::string>{"[UNK]"});
    // counted in code points, not bytes: 100 x "é" (200 bytes) still goes through WordPiece
    std::string accented;
    for (int i = 0; i < 100; ++i) accented += "\xC3\xA9";
    EXPECT_EQ(tok.tokens(accented).size(), 100u);
    EXPECT_EQ(tok.encode("a " + hundred + "a walk"), (std::vector<int>{2, 4, 1, 6, 3}));
}

TEST(Tokenizer, EmptyAndWhitespaceOnlyTextIsAnInputError) {
    const auto tok = tiny();
    for (const std::string text : {std::string(""), std::string(" \t\r\n "),
                                   std::string("\x01\x02\x7F"), std::string("\xE2\x80\x8B"),
                                   std::string("\xC2\xA0\xE3\x80\x80")}) {
        EXPECT_TRUE(tok.tokens(text).empty());
        const std::string msg = input_error_of([&] { tok.encode(text); });
        EXPECT_NE(msg.find("no words"), std::string::npos) << msg;
    }
    // a lone combining mark folds to nothing as well
    EXPECT_TRUE(tok.tokens("\xCC\x81").empty());
}

TEST(Tokenizer, InvalidUtf8IsAnInputErrorNamingTheByte) {
    const auto tok = tiny();
    const struct {
        std::string text;
        std::size_t byte;
        const char* why;
    } cases[] = {
        {"walk\x80", 4, "continuation"},
        {"a \xC3", 2, "cut off"},
        {"\xC3\x28", 0, "missing continuation"},
        {"aa\xC0\xAF", 2, "overlong"},
        {"\xE0\x80\xAF", 0, "overlong"},
        {"x\xED\xA0\x80", 1, "surrogate"},
        {"\xF4\x90\x80\x80", 0, "above U+10FFFF"},
        {"\xFF", 0, "never occurs"},
    };
    for (const auto& c : cases) {
        const std::string msg = input_error_of([&] { tok.encode(c.text); });
        EXPECT_NE(msg.find("invalid UTF-8 at byte " + std::to_string(c.byte)), std::string::npos)
            << msg;
        EXPECT_NE(msg.find(c.why), std::string::npos) << msg;
        EXPECT_THROW(tv::check_utf8(c.text, "--text"), tv::InputError);
    }
    EXPECT_NO_THROW(tv::check_utf8("\xF0\x9F\x98\x80 \xE4\xBA\xBA \xC3\xA9", "--text"));
}

TEST(Tokenizer, PunctuationAsBertDefinesIt) {
    const auto tok = tiny();
    // ASCII symbols that Unicode calls S* count as punctuation for BERT; so do all P* characters
    EXPECT_EQ(tok.basic_words("a$a+a<a=a>a^a`a|a~a"),
              (std::vector<std::string>{"a", "$", "a", "+", "a", "<", "a", "=", "a", ">", "a", "^",
                                        "a", "`", "a", "|", "a", "~", "a"}));
    EXPECT_EQ(tok.basic_words("a\xC2\xBF" "a\xE3\x80\x82" "a"), // ¿ and the ideographic full stop
              (std::vector<std::string>{"a", "\xC2\xBF", "a", "\xE3\x80\x82", "a"}));
    // a non-punctuation symbol (°, So... here U+00B0 is So) stays inside the word
    EXPECT_EQ(tok.basic_words("90\xC2\xB0"), std::vector<std::string>{"90\xC2\xB0"});
}

TEST(Tokenizer, VocabularyFileErrorsNameFileAndLine) {
    EXPECT_NE(input_error_of([] { WordPieceTokenizer::from_vocab_text("[PAD]\n[UNK]\n[CLS]\n", "v.txt"); })
                  .find("[SEP]"),
              std::string::npos);
    const std::string dup =
        input_error_of([] { WordPieceTokenizer::from_vocab_text("[PAD]\n[UNK]\n[CLS]\n[SEP]\na\na\n", "v.txt"); });
    EXPECT_NE(dup.find("v.txt:6"), std::string::npos) << dup;
    EXPECT_NE(dup.find("duplicate token 'a'"), std::string::npos) << dup;
    EXPECT_NE(input_error_of([] { WordPieceTokenizer::from_vocab_text("", "v.txt"); }).find("empty"),
              std::string::npos);
    EXPECT_THROW(WordPieceTokenizer::from_vocab_file("/nonexistent/vocab.txt"), tv::InputError);
    // CRLF line ends are accepted
    const auto crlf = WordPieceTokenizer::from_vocab_text("[PAD]\r\n[UNK]\r\n[CLS]\r\n[SEP]\r\nhi\r\n", "v");
    EXPECT_EQ(crlf.token_to_id("hi"), 4);
    EXPECT_EQ(crlf.vocab_size(), 5u);
}

// Every KIT sentence: no failure, ids in range, [CLS]..[SEP]; for sentences without [UNK], the
// pieces glued together are the lower-cased sentence without spaces, and re-encoding the decoded
// text gives the same ids.
TEST(Tokenizer, AllKitSentencesRoundTrip) {
    const std::string data = tv::test::shared_data_dir();
    TV_REQUIRE_DATA(data, "shared data (KIT annotations, BERT vocab)");
    const auto tok = WordPieceTokenizer::from_vocab_file(vocab_path());
    const auto annotations =
        nlohmann::json::parse(tv::read_file(data + "/fixtures/kit-ml/annotations-tmr.json"));
    int sentences = 0, with_unknown = 0;
    for (const auto& entry : annotations.items()) {
        for (const auto& a : entry.value()["annotations"]) {
            const std::string text = a["text"].get<std::string>();
            std::vector<int> ids;
            ASSERT_NO_THROW(ids = tok.encode(text)) << text;
            ASSERT_GE(ids.size(), 3u) << text;
            EXPECT_EQ(ids.front(), 101);
            EXPECT_EQ(ids.back(), 102);
            bool unknown = false;
            for (int id : ids) {
                ASSERT_GE(id, 0);
                ASSERT_LT(id, 30522);
                unknown = unknown || id == 100;
            }
            ++sentences;
            if (unknown) {
                ++with_unknown;
                continue;
            }
            std::string glued, expected;
            for (const std::string& p : tok.tokens(text)) glued += p.rfind("##", 0) == 0 ? p.substr(2) : p;
            for (char c : text)
                if (c != ' ' && c != '\t' && c != '\n' && c != '\r')
                    expected += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
            EXPECT_EQ(glued, expected) << text;
            EXPECT_EQ(tok.encode(tok.decode(ids)), ids) << text;
        }
    }
    EXPECT_GT(sentences, 12000);
    EXPECT_LT(with_unknown, sentences / 100); // KIT is plain English: unknowns are rare
}

}  // namespace
