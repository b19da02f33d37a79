// Tests of the safetensors reader and writer (model/safetensors.h): round trips, conversions, and
// one test per kind of corrupt file, each checking that the message names the tensor or field.
#include "model/safetensors.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "motion/error.h"
#include "motion/file_io.h"
#include "tests/test_support.h"

namespace {

using tv::DType;
using tv::SafeTensors;
using tv::SafeTensorsWriter;

// A file from a literal header and data section.
std::string make_file(const std::string& header, const std::string& data) {
    std::string out;
    const std::uint64_t n = header.size();
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((n >> (8 * i)) & 0xFF));
    return out + header + data;
}

std::string floats_bytes(const std::vector<float>& v) {
    return std::string(reinterpret_cast<const char*>(v.data()), v.size() * 4);
}

std::string error_of(const std::string& bytes, tv::SafeTensorsLoadOptions options = {}) {
    try {
        SafeTensors::parse(bytes, "w.safetensors", options);
    } catch (const tv::InputError& e) {
        return e.what();
    }
    return "(no InputError)";
}

#define EXPECT_HAS(haystack, needle) \
    EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

TEST(SafeTensors, RoundTripAllDtypesShapesAndMetadata) {
    SafeTensorsWriter w;
    const std::vector<float> f = {1.5f, -2.25f, 0.0f, 3.0e-5f, 1e20f, -0.0f};
    const std::vector<std::int64_t> i = {-1, 0, 1ll << 40, 7};
    const std::uint16_t h[] = {tv::f16_from_float(1.0f), tv::f16_from_float(-0.5f)};
    const std::uint16_t b[] = {tv::bf16_from_float(3.0f)};
    const std::uint8_t u8[] = {1, 2, 255};
    const double d = 0.125;
    w.add_f32("layer.weight", {2, 3}, f.data());
    w.add_f32("scalar", {}, &f[0]);
    w.add_f32("empty", {0, 4}, nullptr);
    w.add_i64("position_ids", {1, 4}, i.data());
    w.add("half", DType::kF16, {2}, h, sizeof h);
    w.add("brain", DType::kBF16, {1}, b, sizeof b);
    w.add("bytes", DType::kU8, {3}, u8, sizeof u8);
    w.add("double", DType::kF64, {1}, &d, sizeof d);
    w.set_metadata("format", "pt");
    w.set_metadata("provenance", "unit test");
    const std::string bytes = w.serialize();

    const SafeTensors st = SafeTensors::parse(bytes, "mem");
    EXPECT_EQ(st.tensors().size(), 8u);
    EXPECT_EQ(st.metadata().at("format"), "pt");
    EXPECT_EQ(st.metadata().at("provenance"), "unit test");
    const tv::TensorInfo& lw = st.at("layer.weight");
    EXPECT_EQ(lw.dtype, DType::kF32);
    EXPECT_EQ(lw.shape, (std::vector<std::int64_t>{2, 3}));
    EXPECT_EQ(lw.numel(), 6);
    EXPECT_EQ(st.to_float32(lw), f);
    EXPECT_EQ(st.to_float32(st.at("scalar")), std::vector<float>{1.5f});
    EXPECT_EQ(st.at("scalar").shape.size(), 0u);
    EXPECT_EQ(st.at("empty").numel(), 0);
    EXPECT_TRUE(st.to_float32(st.at("empty")).empty());
    EXPECT_EQ(st.to_int64(st.at("position_ids")), i);
    EXPECT_EQ(st.to_float32(st.at("half")), (std::vector<float>{1.0f, -0.5f}));
    EXPECT_EQ(st.to_float32(st.at("brain")), std::vector<float>{3.0f});
    EXPECT_EQ(st.to_int64(st.at("bytes")), (std::vector<std::int64_t>{1, 2, 255}));
    EXPECT_EQ(st.to_float32(st.at("double")), std::vector<float>{0.125f});
    EXPECT_THROW(st.to_int64(lw), tv::InputError);
    EXPECT_THROW(st.to_float32(st.at("bytes")), tv::InputError);
    EXPECT_EQ(st.find("nope"), nullptr);
    EXPECT_HAS(std::string([&] {
                   try { st.at("nope"); } catch (const tv::InputError& e) { return std::string(e.what()); }
                   return std::string();
               }()),
               "tensor 'nope' not found");

    // Header padded to 8 bytes and 8-byte types first: every tensor is aligned to its element size.
    std::uint64_t header_len = 0;
    std::memcpy(&header_len, bytes.data(), 8);
    EXPECT_EQ((8 + header_len) % 8, 0u);
    for (const tv::TensorInfo& t : st.tensors())
        EXPECT_EQ((8 + header_len + t.begin) % tv::dtype_size(t.dtype), 0u) << t.name;
}

TEST(SafeTensors, LoadFromFileMapsTheSameContent) {
    const std::string dir = tv::test::make_temp_dir("st");
    SafeTensorsWriter w;
    std::vector<float> v(1000);
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = static_cast<float>(k) * 0.5f;
    w.add_f32("big", {10, 100}, v.data());
    w.write(dir + "/w.safetensors");
    SafeTensors st = SafeTensors::load(dir + "/w.safetensors");
    EXPECT_EQ(st.origin(), dir + "/w.safetensors");
    EXPECT_EQ(st.to_float32(st.at("big")), v);
    SafeTensors moved = std::move(st); // the mapping moves with the object
    EXPECT_EQ(moved.to_float32(moved.at("big"))[999], 499.5f);

    EXPECT_THROW(SafeTensors::load(dir + "/missing.safetensors"), tv::InputError);
    EXPECT_THROW(SafeTensors::load(dir), tv::InputError); // a directory
    EXPECT_THROW(w.write(dir + "/no/such/dir/w.safetensors"), tv::InputError);
}

TEST(SafeTensors, HalfAndBfloat16Conversions) {
    EXPECT_EQ(tv::f16_from_float(1.0f), 0x3C00);
    EXPECT_EQ(tv::f16_from_float(-2.0f), 0xC000);
    EXPECT_EQ(tv::f16_from_float(65504.0f), 0x7BFF);
    EXPECT_EQ(tv::f16_from_float(65519.0f), 0x7BFF);
    EXPECT_EQ(tv::f16_from_float(65520.0f), 0x7C00); // rounds to infinity
    EXPECT_EQ(tv::f16_from_float(std::ldexp(1.0f, -24)), 0x0001);
    EXPECT_EQ(tv::f16_from_float(std::ldexp(1.0f, -25)), 0x0000); // tie to even (0)
    EXPECT_EQ(tv::f16_from_float(std::ldexp(3.0f, -25)), 0x0002); // tie to even (2)
    EXPECT_EQ(tv::f16_from_float(1.0f + std::ldexp(1.0f, -11)), 0x3C00); // tie to even
    EXPECT_EQ(tv::f16_from_float(1.0f + std::ldexp(3.0f, -11)), 0x3C02);
    EXPECT_EQ(tv::f16_from_float(std::numeric_limits<float>::infinity()), 0x7C00);
    EXPECT_TRUE(std::isnan(tv::float_from_f16(tv::f16_from_float(std::nanf("")))));
    EXPECT_EQ(tv::float_from_f16(0x3555), 0.333251953125f);
    EXPECT_EQ(tv::float_from_f16(0x0001), std::ldexp(1.0f, -24));
    EXPECT_EQ(tv::float_from_f16(0x8000), -0.0f);
    for (int bits = 0; bits < 0x7C00; ++bits) // every finite positive half round-trips
        ASSERT_EQ(tv::f16_from_float(tv::float_from_f16(static_cast<std::uint16_t>(bits))), bits);

    EXPECT_EQ(tv::bf16_from_float(1.0f), 0x3F80);
    EXPECT_EQ(tv::bf16_from_float(-3.0f), 0xC040);
    EXPECT_EQ(tv::bf16_from_float(1.0f + std::ldexp(1.0f, -8)), 0x3F80); // tie to even
    EXPECT_EQ(tv::bf16_from_float(1.0f + std::ldexp(3.0f, -8)), 0x3F82);
    EXPECT_EQ(tv::float_from_bf16(0x3F80), 1.0f);
    EXPECT_TRUE(std::isnan(tv::float_from_bf16(tv::bf16_from_float(std::nanf("")))));
    EXPECT_EQ(tv::dtype_from_name("BF16"), DType::kBF16);
    EXPECT_FALSE(tv::dtype_from_name("F8_E4M3").has_value());
}

TEST(SafeTensors, WriterRejectsInvalidTensors) {
    SafeTensorsWriter w;
    const float x[2] = {1, 2};
    w.add_f32("a", {2}, x);
    EXPECT_THROW(w.add_f32("a", {2}, x), std::invalid_argument);
    EXPECT_THROW(w.add_f32("", {2}, x), std::invalid_argument);
    EXPECT_THROW(w.add_f32("__metadata__", {2}, x), std::invalid_argument);
    EXPECT_THROW(w.add("b", DType::kF32, {3}, x, 8), std::invalid_argument);
}

// [SECTION] corrupt files: each names what is wrong

TEST(SafeTensors, TooShortAndHeaderLengthBeyondTheFile) {
    EXPECT_HAS(error_of(""), "too short");
    EXPECT_HAS(error_of("abc"), "too short");
    std::string lie = make_file("{}", "");
    lie[0] = 100; // header says 100 bytes, there are 2
    EXPECT_HAS(error_of(lie), "header length 100 is larger than the file (10 bytes)");
    std::string huge(8, '\xFF');
    EXPECT_HAS(error_of(huge + "{}"), "larger than the file");
}

TEST(SafeTensors, HeaderNotJsonOrNotAnObject) {
    EXPECT_HAS(error_of(make_file("[1,2]", "")), "not a JSON object");
    EXPECT_HAS(error_of(make_file("{\"a\": ", "")), "not valid JSON");
    EXPECT_HAS(error_of(make_file("{\"a\":1}", "")), "tensor 'a': entry must be an object");
    EXPECT_HAS(error_of(make_file("{\"\xC3\x28\":1}", "")), "not valid JSON");
    EXPECT_HAS(error_of(make_file("{\"__metadata__\": {\"k\": 3}}", "")), "'__metadata__' field 'k'");
    // an empty but valid file
    EXPECT_TRUE(SafeTensors::parse(make_file("{}", ""), "m").tensors().empty());
    EXPECT_TRUE(SafeTensors::parse(make_file("{}      ", ""), "m").tensors().empty());
}

TEST(SafeTensors, DuplicateNames) {
    const std::string h =
        R"({"w":{"dtype":"F32","shape":[1],"data_offsets":[0,4]},"w":{"dtype":"F32","shape":[1],"data_offsets":[4,8]}})";
    EXPECT_HAS(error_of(make_file(h, floats_bytes({1, 2}))), "duplicate key 'w'");
    const std::string f = R"({"w":{"dtype":"F32","dtype":"F16","shape":[1],"data_offsets":[0,4]}})";
    EXPECT_HAS(error_of(make_file(f, floats_bytes({1}))), "duplicate key 'dtype'");
}

TEST(SafeTensors, UnknownDtypeAndBadFields) {
    const std::string data = floats_bytes({1});
    EXPECT_HAS(error_of(make_file(R"({"w":{"dtype":"F12","shape":[1],"data_offsets":[0,4]}})", data)),
               "tensor 'w': unknown dtype 'F12'");
    EXPECT_HAS(error_of(make_file(R"({"w":{"shape":[1],"data_offsets":[0,4]}})", data)),
               "tensor 'w': missing string field 'dtype'");
    EXPECT_HAS(error_of(make_file(R"({"w":{"dtype":"F32","shape":[-1],"data_offsets":[0,4]}})", data)),
               "tensor 'w': shape[0] is not a non-negative integer");
    EXPECT_HAS(error_of(make_file(R"({"w":{"dtype":"F32","shape":[1.5],"data_offsets":[0,4]}})", data)),
               "shape[0]");
    EXPECT_HAS(error_of(make_file(R"({"w":{"dtype":"F32","data_offsets":[0,4]}})", data)),
               "tensor 'w': missing array field 'shape'");
    EXPECT_HAS(error_of(make_file(R"({"w":{"dtype":"F32","shape":[1],"data_offsets":[0]}})", data)),
               "tensor 'w': 'data_offsets' must be an array [begin, end]");
    EXPECT_HAS(error_of(make_file(R"({"w":{"dtype":"F32","shape":[1],"data_offsets":[4,0]}})", data)),
               "end before begin");
    EXPECT_HAS(error_of(make_file(R"({"w":{"dtype":"F32","shape":[1],"data_offsets":[0,4],"x":1}})", data)),
               "tensor 'w': unexpected field 'x'");
    EXPECT_HAS(error_of(make_file(
                   R"({"w":{"dtype":"F32","shape":[4294967296,4294967296],"data_offsets":[0,4]}})", data)),
               "impossibly large");
}

TEST(SafeTensors, TruncatedDataAndOffsetsOutOfRange) {
    SafeTensorsWriter w;
    const std::vector<float> v(16, 1.0f);
    w.add_f32("a", {16}, v.data());
    w.add_f32("b", {16}, v.data());
    const std::string good = w.serialize();
    EXPECT_NO_THROW(SafeTensors::parse(good, "m"));
    const std::string cut = good.substr(0, good.size() - 10);
    EXPECT_HAS(error_of(cut), "tensor 'b': data_offsets end 128 lies beyond the data section (118 bytes)");
    EXPECT_HAS(error_of(make_file(R"({"w":{"dtype":"F32","shape":[2],"data_offsets":[0,8]}})", floats_bytes({1}))),
               "the file is truncated or its header lies");
}

TEST(SafeTensors, SizeDoesNotMatchShape) {
    EXPECT_HAS(error_of(make_file(R"({"w":{"dtype":"F32","shape":[3],"data_offsets":[0,8]}})", floats_bytes({1, 2}))),
               "tensor 'w': 8 bytes of data but shape [3] of F32 needs 12");
    EXPECT_HAS(error_of(make_file(R"({"w":{"dtype":"BF16","shape":[2,2],"data_offsets":[0,4]}})", floats_bytes({1}))),
               "shape [2, 2] of BF16 needs 8");
}

TEST(SafeTensors, OverlapsHolesAndTrailingBytes) {
    const std::string data = floats_bytes({1, 2, 3});
    EXPECT_HAS(error_of(make_file(
                   R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},"b":{"dtype":"F32","shape":[2],"data_offsets":[4,12]}})",
                   data)),
               "tensor 'b': data [4, 12) overlaps tensor 'a' [0, 8)");
    EXPECT_HAS(error_of(make_file(
                   R"({"a":{"dtype":"F32","shape":[1],"data_offsets":[0,4]},"b":{"dtype":"F32","shape":[1],"data_offsets":[8,12]}})",
                   data)),
               "tensor 'b': data starts at 8 but the previous tensor ends at 4");
    EXPECT_HAS(error_of(make_file(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]}})", data)),
               "4 bytes after the last tensor's data");
    EXPECT_HAS(error_of(make_file(R"({"a":{"dtype":"F32","shape":[1],"data_offsets":[4,8]}})", floats_bytes({1, 2}))),
               "tensor 'a': data starts at 4 but the previous tensor ends at 0");
}

TEST(SafeTensors, NonFiniteValuesNameTensorAndIndex) {
    for (DType dtype : {DType::kF32, DType::kF16, DType::kBF16, DType::kF64}) {
        for (float bad : {std::nanf(""), std::numeric_limits<float>::infinity(),
                          -std::numeric_limits<float>::infinity()}) {
            SafeTensorsWriter w;
            const float ok[3] = {1, 2, 3};
            w.add_f32("fine", {3}, ok);
            std::string bytes;
            for (int k = 0; k < 5; ++k) {
                const float v = k == 3 ? bad : 0.5f;
                if (dtype == DType::kF32) bytes.append(reinterpret_cast<const char*>(&v), 4);
                if (dtype == DType::kF64) {
                    const double d = v;
                    bytes.append(reinterpret_cast<const char*>(&d), 8);
                }
                if (dtype == DType::kF16 || dtype == DType::kBF16) {
                    const std::uint16_t h = dtype == DType::kF16 ? tv::f16_from_float(v) : tv::bf16_from_float(v);
                    bytes.append(reinterpret_cast<const char*>(&h), 2);
                }
            }
            w.add("layer.3.bias", dtype, {5}, bytes.data(), bytes.size());
            const std::string file = w.serialize();
            const std::string msg = error_of(file);
            EXPECT_HAS(msg, "tensor 'layer.3.bias': non-finite value");
            EXPECT_HAS(msg, "at flat index 3 of shape [5]");
            EXPECT_HAS(msg, std::isnan(bad) ? "NaN" : (bad > 0 ? "+Inf" : "-Inf"));
            tv::SafeTensorsLoadOptions lax;
            lax.check_finite = false;
            EXPECT_NO_THROW(SafeTensors::parse(file, "m", lax));
        }
    }
}

}  // namespace
