// tokenizer.cpp: BERT uncased WordPiece (see tokenizer.h for the pipeline and the input contract).
#include "model/tokenizer.h"

#include <stdexcept>

#include "model/unicode_tables.h"
#include "motion/error.h"
#include "motion/file_io.h"

namespace tv {
namespace {

[[noreturn]] void utf8_fail(const std::string& what, std::size_t byte, const char* why) {
    throw InputError(what + ": invalid UTF-8 at byte " + std::to_string(byte) + ": " + why);
}

// Strict UTF-8 decoding: shortest form only, no surrogates, nothing above U+10FFFF.
std::u32string decode_utf8(const std::string& text, const std::string& what) {
    std::u32string out;
    out.reserve(text.size());
    const auto* s = reinterpret_cast<const unsigned char*>(text.data());
    const std::size_t n = text.size();
    std::size_t i = 0;
    auto fail = [&](const char* why) { utf8_fail(what, i, why); };
    while (i < n) {
        const unsigned char b = s[i];
        if (b < 0x80) {
            out.push_back(b);
            ++i;
            continue;
        }
        int len = 0;
        char32_t cp = 0;
        char32_t min = 0;
        if ((b & 0xE0) == 0xC0) { len = 2; cp = b & 0x1F; min = 0x80; }
        else if ((b & 0xF0) == 0xE0) { len = 3; cp = b & 0x0F; min = 0x800; }
        else if ((b & 0xF8) == 0xF0) { len = 4; cp = b & 0x07; min = 0x10000; }
        else if ((b & 0xC0) == 0x80) fail("unexpected continuation byte");
        else fail("byte 0xF8-0xFF never occurs in UTF-8");
        if (i + len > n) fail("sequence cut off by the end of the text");
        for (int k = 1; k < len; ++k) {
            if ((s[i + k] & 0xC0) != 0x80) fail("missing continuation byte");
            cp = (cp << 6) | (s[i + k] & 0x3F);
        }
        if (cp < min) fail("overlong encoding");
        if (cp >= 0xD800 && cp <= 0xDFFF) fail("encoded UTF-16 surrogate");
        if (cp > 0x10FFFF) fail("code point above U+10FFFF");
        out.push_back(cp);
        i += len;
    }
    return out;
}

void append_utf8(char32_t c, std::string& out) {
    if (c < 0x80) {
        out.push_back(static_cast<char>(c));
    } else if (c < 0x800) {
        out.push_back(static_cast<char>(0xC0 | (c >> 6)));
        out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
    } else if (c < 0x10000) {
        out.push_back(static_cast<char>(0xE0 | (c >> 12)));
        out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
        out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
    } else {
        out.push_back(static_cast<char>(0xF0 | (c >> 18)));
        out.push_back(static_cast<char>(0x80 | ((c >> 12) & 0x3F)));
        out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
        out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
    }
}

std::string to_utf8(const char32_t* begin, const char32_t* end) {
    std::string out;
    for (const char32_t* p = begin; p != end; ++p) append_utf8(*p, out);
    return out;
}

// BERT's _is_chinese_char: the CJK Unified Ideographs blocks and their extensions, plus the
// compatibility ideographs. Hiragana, Katakana and Hangul are not in it (they are letters).
bool is_cjk(char32_t c) {
    return (c >= 0x4E00 && c <= 0x9FFF) || (c >= 0x3400 && c <= 0x4DBF) ||
           (c >= 0x20000 && c <= 0x2A6DF) || (c >= 0x2A700 && c <= 0x2B73F) ||
           (c >= 0x2B740 && c <= 0x2B81F) || (c >= 0x2B820 && c <= 0x2CEAF) ||
           (c >= 0xF900 && c <= 0xFAFF) || (c >= 0x2F800 && c <= 0x2FA1F);
}

// Lower-case + NFD + drop Mn for one code point (BERT: token.lower() then _run_strip_accents).
void append_folded(char32_t c, std::u32string& out) {
    if (c >= 0xAC00 && c <= 0xD7A3) {
        // Hangul syllable: NFD is the algorithmic split into leading consonant, vowel and optional
        // trailing consonant jamo (Unicode ch. 3.12); none of them is a mark, so all are kept.
        const char32_t s = c - 0xAC00;
        out.push_back(0x1100 + s / 588);
        out.push_back(0x1161 + (s % 588) / 28);
        if (s % 28 != 0) out.push_back(0x11A7 + s % 28);
        return;
    }
    if (unicode::is_nonspacing_mark(c)) return;
    char32_t folded[3];
    int n = 0;
    if (unicode::find_fold(c, folded, &n)) {
        out.append(folded, folded + n);
        return;
    }
    out.push_back(c);
}

// Steps 1-3 of tokenizer.h on decoded text: the normalised words.
std::vector<std::u32string> split_words(const std::u32string& text) {
    std::vector<std::u32string> words;
    std::u32string raw; // one whitespace-delimited word before folding
    auto flush = [&]() {
        if (raw.empty()) return;
        std::u32string folded;
        for (char32_t c : raw) append_folded(c, folded);
        raw.clear();
        std::u32string word;
        for (char32_t c : folded) {
            if (unicode::is_punctuation(c)) {
                if (!word.empty()) words.push_back(std::move(word));
                word.clear();
                words.push_back(std::u32string(1, c));
            } else {
                word.push_back(c);
            }
        }
        if (!word.empty()) words.push_back(std::move(word));
    };
    for (char32_t c : text) {
        if (c == 0 || c == 0xFFFD || unicode::is_other(c)) continue;
        if (unicode::is_whitespace(c)) {
            flush();
        } else if (is_cjk(c)) {
            flush();
            raw.push_back(c);
            flush();
        } else {
            raw.push_back(c);
        }
    }
    flush();
    return words;
}

}  // namespace

void check_utf8(const std::string& text, const std::string& what) { decode_utf8(text, what); }

WordPieceTokenizer WordPieceTokenizer::from_vocab_file(const std::string& path) {
    return from_vocab_text(read_file(path), path);
}

WordPieceTokenizer WordPieceTokenizer::from_vocab_text(const std::string& text,
                                                       const std::string& origin) {
    WordPieceTokenizer tok;
    std::size_t pos = 0;
    int line = 1;
    while (pos < text.size()) {
        std::size_t nl = text.find('\n', pos);
        const bool last = nl == std::string::npos;
        std::string token = text.substr(pos, last ? std::string::npos : nl - pos);
        if (!token.empty() && token.back() == '\r') token.pop_back();
        try {
            check_utf8(token, "token");
        } catch (const InputError& e) {
            throw_input_error(origin, line, e.what());
        }
        const int id = static_cast<int>(tok.id_to_token_.size());
        if (!tok.token_to_id_.emplace(token, id).second)
            throw_input_error(origin, line,
                              "duplicate token '" + token + "' (first on line " +
                                  std::to_string(tok.token_to_id_[token] + 1) + ")");
        tok.id_to_token_.push_back(std::move(token));
        if (last) break;
        pos = nl + 1;
        ++line;
    }
    if (tok.id_to_token_.empty()) throw_input_error(origin, 0, "empty vocabulary");
    auto special = [&](const char* name) {
        const int id = tok.token_to_id(name);
        if (id < 0)
            throw_input_error(origin, 0,
                              std::string("vocabulary lacks the special token ") + name);
        return id;
    };
    tok.pad_id_ = special("[PAD]");
    tok.unk_id_ = special("[UNK]");
    tok.cls_id_ = special("[CLS]");
    tok.sep_id_ = special("[SEP]");
    return tok;
}

int WordPieceTokenizer::token_to_id(const std::string& token) const {
    auto it = token_to_id_.find(token);
    return it == token_to_id_.end() ? -1 : it->second;
}

const std::string& WordPieceTokenizer::id_to_token(int id) const {
    if (id < 0 || static_cast<std::size_t>(id) >= id_to_token_.size())
        throw std::out_of_range("token id " + std::to_string(id) + " outside the vocabulary of " +
                                std::to_string(id_to_token_.size()));
    return id_to_token_[id];
}

std::vector<std::string> WordPieceTokenizer::basic_words(const std::string& text) const {
    std::vector<std::string> out;
    for (const std::u32string& w : split_words(decode_utf8(text, "text")))
        out.push_back(to_utf8(w.data(), w.data() + w.size()));
    return out;
}

std::vector<std::string> WordPieceTokenizer::wordpiece(const std::string& word) const {
    const std::u32string chars = decode_utf8(word, "word");
    if (chars.empty()) return {};
    if (chars.size() > static_cast<std::size_t>(kMaxInputCharsPerWord)) return {"[UNK]"};
    std::vector<std::string> pieces;
    std::size_t start = 0;
    while (start < chars.size()) {
        // Longest vocabulary entry that starts at `start` ("##" marks a continuation).
        std::size_t end = chars.size();
        std::string found;
        while (end > start) {
            std::string candidate = start > 0 ? "##" : "";
            candidate += to_utf8(chars.data() + start, chars.data() + end);
            if (token_to_id_.count(candidate)) {
                found = std::move(candidate);
                break;
            }
            --end;
        }
        if (found.empty()) return {"[UNK]"}; // BERT: the whole word, not just the rest
        pieces.push_back(std::move(found));
        start = end;
    }
    return pieces;
}

std::vector<std::string> WordPieceTokenizer::tokens(const std::string& text) const {
    std::vector<std::string> out;
    for (const std::string& word : basic_words(text))
        for (std::string& piece : wordpiece(word)) out.push_back(std::move(piece));
    return out;
}

std::vector<int> WordPieceTokenizer::encode(const std::string& text) const {
    const std::vector<std::string> pieces = tokens(text);
    if (pieces.empty())
        throw InputError("text: no words to encode (the text is empty, whitespace or control "
                         "characters only)");
    const std::size_t total = pieces.size() + 2;
    if (total > static_cast<std::size_t>(kMaxPositions))
        throw InputError("text: " + std::to_string(total) +
                         " tokens with [CLS] and [SEP], more than the " +
                         std::to_string(kMaxPositions) +
                         " positions DistilBERT accepts; shorten the text (it is not truncated, "
                         "so the motion always matches the whole sentence)");
    std::vector<int> ids;
    ids.reserve(total);
    ids.push_back(cls_id_);
    for (const std::string& p : pieces) {
        const int id = token_to_id(p);
        ids.push_back(id >= 0 ? id : unk_id_);
    }
    ids.push_back(sep_id_);
    return ids;
}

std::string WordPieceTokenizer::decode(const std::vector<int>& ids) const {
    std::string out;
    for (int id : ids) {
        if (id == cls_id_ || id == sep_id_ || id == pad_id_) continue;
        const std::string& t = id_to_token(id);
        if (t.size() > 2 && t[0] == '#' && t[1] == '#' && !out.empty()) {
            out += t.substr(2);
        } else {
            if (!out.empty()) out += ' ';
            out += t;
        }
    }
    return out;
}

}  // namespace tv
