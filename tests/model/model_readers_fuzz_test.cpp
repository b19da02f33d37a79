// Bounded, seeded fuzzing of the two readers that take untrusted bytes: the safetensors header
// reader and the tokenizer. Each must either succeed with consistent results or throw InputError:
// never crash, hang, or throw anything else. About a second each (a fixed number of iterations).
#include <random>
#include <string>
#include <vector>

#include "model/safetensors.h"
#include "model/tokenizer.h"
#include "motion/error.h"
#include "tests/test_support.h"

namespace {

std::string valid_file() {
    tv::SafeTensorsWriter w;
    const std::vector<float> f = {1, 2, 3, 4, 5, 6};
    const std::vector<std::int64_t> i = {7, 8};
    const std::uint16_t h[2] = {0x3C00, 0x4000};
    w.add_f32("encoder.layers.0.linear1.weight", {2, 3}, f.data());
    w.add_f32("mu_token", {}, f.data());
    w.add_i64("position_ids", {1, 2}, i.data());
    w.add("half", tv::DType::kBF16, {2}, h, sizeof h);
    w.set_metadata("format", "pt");
    return w.serialize();
}

// Consistency of a file the reader accepted.
void check_accepted(const tv::SafeTensors& st, std::size_t file_size) {
    for (const tv::TensorInfo& t : st.tensors()) {
        ASSERT_LE(t.begin, t.end);
        ASSERT_LE(t.end, file_size);
        ASSERT_EQ(t.nbytes(), static_cast<std::size_t>(t.numel()) * tv::dtype_size(t.dtype));
        if (tv::dtype_is_float(t.dtype)) {
            for (float v : st.to_float32(t)) ASSERT_TRUE(std::isfinite(v)) << t.name;
        } else {
            st.to_int64(t);
        }
    }
}

TEST(ModelReadersFuzz, SafetensorsMutations) {
    const std::string base = valid_file();
    std::mt19937 rng(1234);
    const std::string tokens[] = {"{", "}", "[", "]", ",", ":", "\"", "0", "-1", "1e400", "\"F32\"",
                                  "\"dtype\"", "\"shape\"", "\"data_offsets\"", "null", "\\u0000",
                                  "18446744073709551616", "\xFF"};
    int accepted = 0, rejected = 0;
    for (int iter = 0; iter < 20000; ++iter) {
        std::string f = base;
        const int kind = static_cast<int>(rng() % 5);
        const int edits = 1 + static_cast<int>(rng() % 4);
        for (int e = 0; e < edits && !f.empty(); ++e) {
            const std::size_t pos = rng() % f.size();
            switch (kind) {
            case 0: f[pos] = static_cast<char>(f[pos] ^ (1u << (rng() % 8))); break;       // bit flip
            case 1: f[pos] = static_cast<char>(rng()); break;                              // byte
            case 2: f.resize(pos); break;                                                  // truncate
            case 3: f.insert(pos, tokens[rng() % std::size(tokens)]); break;              // JSON noise
            case 4: f.erase(pos, 1 + rng() % 8); break;                                   // delete
            }
        }
        try {
            const tv::SafeTensors st = tv::SafeTensors::parse(f, "fuzz");
            check_accepted(st, f.size());
            ++accepted;
        } catch (const tv::InputError&) {
            ++rejected;
        }
    }
    EXPECT_GT(rejected, 10000); // most mutations corrupt the file ...
    EXPECT_GT(accepted, 10);    // ... but flips in the data section of integers remain valid
}

TEST(ModelReadersFuzz, SafetensorsRandomHeaders) {
    std::mt19937 rng(99);
    const char alphabet[] = "{}[],:\"0123456789-.eE FIBU_adhpstynmoe\\";
    for (int iter = 0; iter < 20000; ++iter) {
        std::string header;
        const int n = static_cast<int>(rng() % 64);
        for (int k = 0; k < n; ++k) header.push_back(alphabet[rng() % (sizeof alphabet - 1)]);
        std::string data(rng() % 32, '\0');
        std::string f;
        const std::uint64_t len = rng() % 4 == 0 ? rng() : header.size();
        for (int i = 0; i < 8; ++i) f.push_back(static_cast<char>((len >> (8 * i)) & 0xFF));
        f += header + data;
        try {
            const tv::SafeTensors st = tv::SafeTensors::parse(f, "fuzz");
            check_accepted(st, f.size());
        } catch (const tv::InputError&) {
        }
    }
}

TEST(ModelReadersFuzz, TokenizerRandomBytesAndCodePoints) {
    std::string vocab = "[PAD]\n[UNK]\n[CLS]\n[SEP]\n";
    for (const char* t : {"a", "##a", "walk", "##s", "##ing", "person", ".", "'", "t", "人", "e", "##e"})
        vocab += std::string(t) + "\n";
    const auto tok = tv::WordPieceTokenizer::from_vocab_text(vocab, "fuzz-vocab");
    std::mt19937 rng(7);
    // Code points from every region the tokenizer treats specially.
    const char32_t interesting[] = {0x0,    0x7,    0x9,     0xA,     0x20,    0x41,   0x61,
                                    0x27,   0x2E,   0x7F,    0x85,    0xA0,    0xC9,   0xDF,
                                    0x130,  0x301,  0x345,   0x3A3,   0x1E9E,  0x200B, 0x2028,
                                    0x2014, 0x3000, 0x4EBA,  0xAC00,  0xD7A3,  0xF900, 0xFFFD,
                                    0xFEFF, 0xE000, 0x1F600, 0x20000, 0xE0001, 0x10FFFF};
    auto append_utf8 = [](char32_t c, std::string& s) {
        if (c < 0x80) s += static_cast<char>(c);
        else if (c < 0x800) { s += static_cast<char>(0xC0 | (c >> 6)); s += static_cast<char>(0x80 | (c & 0x3F)); }
        else if (c < 0x10000) { s += static_cast<char>(0xE0 | (c >> 12)); s += static_cast<char>(0x80 | ((c >> 6) & 0x3F)); s += static_cast<char>(0x80 | (c & 0x3F)); }
        else { s += static_cast<char>(0xF0 | (c >> 18)); s += static_cast<char>(0x80 | ((c >> 12) & 0x3F)); s += static_cast<char>(0x80 | ((c >> 6) & 0x3F)); s += static_cast<char>(0x80 | (c & 0x3F)); }
    };
    int encoded = 0, rejected = 0;
    for (int iter = 0; iter < 20000; ++iter) {
        std::string text;
        const int n = static_cast<int>(rng() % 40);
        const bool raw = iter % 4 == 0; // a quarter: arbitrary bytes (mostly invalid UTF-8)
        for (int k = 0; k < n; ++k) {
            if (raw) {
                text += static_cast<char>(rng());
            } else if (rng() % 3 == 0) {
                char32_t c = static_cast<char32_t>(rng() % 0x110000);
                if (c >= 0xD800 && c <= 0xDFFF) c = 0x20;
                append_utf8(c, text);
            } else {
                append_utf8(interesting[rng() % std::size(interesting)], text);
            }
        }
        try {
            const std::vector<int> ids = tok.encode(text);
            ASSERT_GE(ids.size(), 3u);
            ASSERT_LE(ids.size(), 512u);
            ASSERT_EQ(ids.front(), tok.cls_id());
            ASSERT_EQ(ids.back(), tok.sep_id());
            for (int id : ids) ASSERT_TRUE(id >= 0 && id < static_cast<int>(tok.vocab_size()));
            // the normalised words are valid UTF-8 and contain no whitespace or control characters
            for (const std::string& w : tok.basic_words(text)) {
                ASSERT_FALSE(w.empty());
                tv::check_utf8(w, "word");
                for (char c : w) ASSERT_FALSE(c == ' ' || (static_cast<unsigned char>(c) < 0x20));
            }
            ++encoded;
        } catch (const tv::InputError&) {
            ++rejected;
        }
    }
    EXPECT_GT(encoded, 5000);
    EXPECT_GT(rejected, 1000);
}

}  // namespace
