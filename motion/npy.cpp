// npy.cpp: a strict, bounds-checked .npy parser and a numpy-compatible writer.
#include "motion/npy.h"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "motion/error.h"
#include "motion/file_io.h"

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "npy.cpp assumes a little-endian host (float bytes are copied as they are)"
#endif

namespace tv {
namespace {

const char kMagic[] = "\x93NUMPY";
constexpr size_t kMagicLen = 6;

[[noreturn]] void fail(const std::string& name, const std::string& field, const std::string& msg) {
    throw_input_error(name, 0, "NPY field '" + field + "': " + msg);
}

// A tiny parser for the Python dict literal of an NPY header:
//   {'descr': '<f4', 'fortran_order': False, 'shape': (2, 21, 3), }
class HeaderParser {
public:
    HeaderParser(const std::string& text, const std::string& name) : s_(text), name_(name) {}

    void parse(std::string& descr, bool& fortran, std::vector<size_t>& shape) {
        bool have_descr = false, have_fortran = false, have_shape = false;
        skip_ws();
        expect('{', "header");
        skip_ws();
        while (peek() != '}') {
            const std::string key = string_literal("header");
            skip_ws();
            expect(':', "header");
            skip_ws();
            if (key == "descr") {
                if (have_descr) fail(name_, "descr", "given twice");
                if (peek() != '\'' && peek() != '"') fail(name_, "descr", "expected a dtype string such as '<f4'");
                descr = string_literal("descr");
                have_descr = true;
            } else if (key == "fortran_order") {
                if (have_fortran) fail(name_, "fortran_order", "given twice");
                fortran = boolean();
                have_fortran = true;
            } else if (key == "shape") {
                if (have_shape) fail(name_, "shape", "given twice");
                shape = tuple();
                have_shape = true;
            } else {
                fail(name_, "header", "unexpected key '" + key + "'");
            }
            skip_ws();
            if (peek() == ',') {
                ++i_;
                skip_ws();
            } else if (peek() != '}') {
                fail(name_, "header", "expected ',' or '}' in the header dictionary");
            }
        }
        ++i_;
        skip_ws();
        if (i_ != s_.size()) fail(name_, "header", "unexpected text after the header dictionary");
        if (!have_descr) fail(name_, "descr", "missing");
        if (!have_fortran) fail(name_, "fortran_order", "missing");
        if (!have_shape) fail(name_, "shape", "missing");
    }

private:
    char peek() const {
        if (i_ >= s_.size()) fail(name_, "header", "header dictionary is truncated");
        return s_[i_];
    }
    void skip_ws() {
        while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
    }
    void expect(char c, const char* field) {
        if (peek() != c) fail(name_, field, std::string("expected '") + c + "'");
        ++i_;
    }
    std::string string_literal(const char* field) {
        const char q = peek();
        if (q != '\'' && q != '"') fail(name_, field, "expected a quoted string");
        ++i_;
        std::string out;
        while (peek() != q) {
            if (s_[i_] == '\\') fail(name_, field, "escape sequences are not supported");
            out += s_[i_++];
        }
        ++i_;
        return out;
    }
    bool boolean() {
        if (s_.compare(i_, 4, "True") == 0) {
            i_ += 4;
            return true;
        }
        if (s_.compare(i_, 5, "False") == 0) {
            i_ += 5;
            return false;
        }
        fail(name_, "fortran_order", "expected True or False");
    }
    std::vector<size_t> tuple() {
        std::vector<size_t> dims;
        expect('(', "shape");
        skip_ws();
        while (peek() != ')') {
            if (!std::isdigit(static_cast<unsigned char>(peek())))
                fail(name_, "shape", "expected a non-negative integer dimension");
            size_t v = 0;
            while (std::isdigit(static_cast<unsigned char>(peek()))) {
                const size_t digit = static_cast<size_t>(s_[i_] - '0');
                if (v > (std::numeric_limits<size_t>::max() - digit) / 10) fail(name_, "shape", "dimension too large");
                v = v * 10 + digit;
                ++i_;
            }
            // Python longs may carry an 'L' suffix in files written by Python 2.
            if (peek() == 'L') ++i_;
            dims.push_back(v);
            skip_ws();
            if (peek() == ',') {
                ++i_;
                skip_ws();
            } else if (peek() != ')') {
                fail(name_, "shape", "expected ',' or ')'");
            }
        }
        ++i_;
        if (dims.size() > 32) fail(name_, "shape", "more than 32 dimensions");
        return dims;
    }

    const std::string& s_;
    const std::string& name_;
    size_t i_ = 0;
};

uint32_t read_le(const std::string& b, size_t at, int bytes) {
    uint32_t v = 0;
    for (int k = bytes - 1; k >= 0; --k) v = (v << 8) | static_cast<uint8_t>(b[at + k]);
    return v;
}

std::string shape_text(const std::vector<size_t>& shape) {
    std::string s = "(";
    for (size_t i = 0; i < shape.size(); ++i) {
        if (i) s += ", ";
        s += std::to_string(shape[i]);
    }
    if (shape.size() == 1) s += ",";
    return s + ")";
}

void check_finite(const NpyArray& a, const std::string& name) {
    for (size_t i = 0; i < a.data.size(); ++i)
        if (!std::isfinite(a.data[i]))
            fail(name, "data", "value " + std::to_string(i) + " is not finite (NaN or infinity)");
}

}  // namespace

size_t NpyArray::size() const {
    size_t n = 1;
    for (size_t d : shape) n *= d;
    return n;
}

NpyArray parse_npy(const std::string& bytes, const std::string& name) {
    if (bytes.size() < kMagicLen + 2 || std::memcmp(bytes.data(), kMagic, kMagicLen) != 0)
        fail(name, "magic", "not an NPY file (missing the \\x93NUMPY signature)");
    const int major = static_cast<uint8_t>(bytes[6]), minor = static_cast<uint8_t>(bytes[7]);
    if ((major != 1 && major != 2 && major != 3) || minor != 0)
        fail(name, "version", "unsupported format version " + std::to_string(major) + "." + std::to_string(minor));
    const int len_bytes = major == 1 ? 2 : 4;
    const size_t prefix = kMagicLen + 2 + static_cast<size_t>(len_bytes);
    if (bytes.size() < prefix) fail(name, "header", "file ends inside the header length");
    const size_t header_len = read_le(bytes, kMagicLen + 2, len_bytes);
    if (header_len > bytes.size() - prefix) fail(name, "header", "file ends inside the header");
    const std::string header = bytes.substr(prefix, header_len);

    std::string descr;
    bool fortran = false;
    NpyArray out;
    HeaderParser(header, name).parse(descr, fortran, out.shape);
    size_t item = 0;
    if (descr == "<f4") {
        out.dtype = NpyDtype::kFloat32;
        item = 4;
    } else if (descr == "<f8") {
        out.dtype = NpyDtype::kFloat64;
        item = 8;
    } else if (descr == ">f4" || descr == ">f8") {
        fail(name, "descr", "big-endian data ('" + descr + "') is not supported; expected '<f4' or '<f8'");
    } else {
        fail(name, "descr", "unsupported dtype '" + descr + "'; expected little-endian float32 '<f4' or float64 '<f8'");
    }
    if (fortran) fail(name, "fortran_order", "Fortran-order arrays are not supported; save with C order");

    size_t count = 1;
    for (size_t d : out.shape) {
        if (d != 0 && count > std::numeric_limits<size_t>::max() / item / d)
            fail(name, "shape", shape_text(out.shape) + " is too large");
        count *= d;
    }
    const size_t available = bytes.size() - prefix - header_len;
    if (available < count * item)
        fail(name, "data", "truncated: shape " + shape_text(out.shape) + " needs " + std::to_string(count * item) +
                               " bytes, the file has " + std::to_string(available));
    if (available > count * item)
        fail(name, "data", std::to_string(available - count * item) + " unexpected bytes after shape " +
                               shape_text(out.shape));
    out.data.resize(count);
    const char* p = bytes.data() + prefix + header_len;
    if (item == 4) {
        for (size_t i = 0; i < count; ++i) {
            float f;
            std::memcpy(&f, p + 4 * i, 4);
            out.data[i] = f;
        }
    } else if (count > 0) {
        std::memcpy(out.data.data(), p, 8 * count);
    }
    return out;
}

NpyArray read_npy_file(const std::string& path) { return parse_npy(read_file(path), path); }

std::string serialise_npy(const NpyArray& array, NpyDtype dtype) {
    if (array.data.size() != array.size())
        throw std::invalid_argument("serialise_npy: data size does not match the shape");
    std::string dict = std::string("{'descr': '") + (dtype == NpyDtype::kFloat32 ? "<f4" : "<f8") +
                       "', 'fortran_order': False, 'shape': " + shape_text(array.shape) + ", }";
    // numpy pads magic + length + dictionary + '\n' to a multiple of 64 bytes.
    int major = 1;
    size_t prefix = kMagicLen + 2 + 2;
    size_t total = prefix + dict.size() + 1;
    if (((total + 63) / 64) * 64 - prefix > 65535) {
        major = 2;
        prefix = kMagicLen + 2 + 4;
        total = prefix + dict.size() + 1;
    }
    const size_t padded = (total + 63) / 64 * 64;
    dict.append(padded - total, ' ');
    dict += '\n';
    const size_t header_len = dict.size();

    std::string out(kMagic, kMagicLen);
    out += static_cast<char>(major);
    out += '\0';
    for (int k = 0; k < (major == 1 ? 2 : 4); ++k) out += static_cast<char>((header_len >> (8 * k)) & 0xff);
    out += dict;
    const size_t item = dtype == NpyDtype::kFloat32 ? 4 : 8;
    const size_t start = out.size();
    out.resize(start + array.data.size() * item);
    char* p = &out[start];
    for (size_t i = 0; i < array.data.size(); ++i) {
        if (item == 4) {
            const float f = static_cast<float>(array.data[i]);
            std::memcpy(p + 4 * i, &f, 4);
        } else {
            std::memcpy(p + 8 * i, &array.data[i], 8);
        }
    }
    return out;
}

void write_npy_file(const std::string& path, const NpyArray& array, NpyDtype dtype) {
    write_file_atomically(path, serialise_npy(array, dtype));
}

NpyArray motion_to_npy(const Motion& motion) {
    NpyArray a;
    a.shape = {static_cast<size_t>(motion.frames()), static_cast<size_t>(kNumJoints), 3};
    a.dtype = NpyDtype::kFloat64;
    a.data.reserve(motion.joints.size() * 3);
    for (const glm::vec3& p : motion.joints) {
        a.data.push_back(p.x);
        a.data.push_back(p.y);
        a.data.push_back(p.z);
    }
    return a;
}

Motion motion_from_npy(const NpyArray& array, float fps, const std::string& name) {
    const bool joints3 = array.shape.size() == 3 && array.shape[1] == kNumJoints && array.shape[2] == 3;
    const bool flat = array.shape.size() == 2 && array.shape[1] == kNumJoints * 3;
    if (!joints3 && !flat)
        fail(name, "shape", shape_text(array.shape) + " is not a motion of the MMM skeleton; expected (T, 21, 3) or (T, 63)");
    if (array.shape[0] == 0) fail(name, "shape", shape_text(array.shape) + " has no frames");
    if (array.data.size() != array.size()) fail(name, "data", "size does not match the shape");
    check_finite(array, name);
    Motion m = make_motion(static_cast<int>(array.shape[0]), fps);
    for (size_t i = 0; i < m.joints.size(); ++i)
        m.joints[i] = glm::vec3(static_cast<float>(array.data[3 * i]), static_cast<float>(array.data[3 * i + 1]),
                                static_cast<float>(array.data[3 * i + 2]));
    return m;
}

NpyArray features_to_npy(const Features& features) {
    NpyArray a;
    a.shape = {static_cast<size_t>(features.frames), static_cast<size_t>(kNumFeatures)};
    a.dtype = NpyDtype::kFloat32;
    a.data.assign(features.values.begin(), features.values.end());
    return a;
}

Features features_from_npy(const NpyArray& array, const std::string& name) {
    if (array.shape.size() != 2 || array.shape[1] != static_cast<size_t>(kNumFeatures))
        fail(name, "shape", shape_text(array.shape) + " is not a feature array; expected (T, 64)");
    if (array.data.size() != array.size()) fail(name, "data", "size does not match the shape");
    check_finite(array, name);
    Features f = make_features(static_cast<int>(array.shape[0]));
    for (size_t i = 0; i < f.values.size(); ++i) f.values[i] = static_cast<float>(array.data[i]);
    return f;
}

}  // namespace tv
