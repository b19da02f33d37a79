// Tests of the NPY reader/writer: round trips, numpy-written bytes, malformed files, fuzzing.
#include "motion/npy.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "motion/error.h"
#include "motion/file_io.h"
#include "tests/test_support.h"

namespace tv {
namespace {

// Builds .npy bytes with an arbitrary header text (for malformed cases).
std::string npy_bytes(const std::string& dict, const std::string& payload, int major = 1) {
    std::string h = dict;
    const size_t prefix = major == 1 ? 10 : 12;
    while ((prefix + h.size() + 1) % 64 != 0) h += ' ';
    h += '\n';
    std::string out = std::string("\x93NUMPY", 6);
    out += static_cast<char>(major);
    out += '\0';
    for (int k = 0; k < (major == 1 ? 2 : 4); ++k) out += static_cast<char>((h.size() >> (8 * k)) & 0xff);
    return out + h + payload;
}

std::string floats(const std::vector<float>& v) {
    return std::string(reinterpret_cast<const char*>(v.data()), v.size() * 4);
}

// The message of the InputError thrown by parsing `bytes`, or "" if nothing was thrown.
std::string error_of(const std::string& bytes) {
    return test::input_error_of([&] { parse_npy(bytes, "x.npy"); });
}

TEST(Npy, RoundTripFloat32AndFloat64) {
    NpyArray a;
    a.shape = {3, 21, 3};
    for (size_t i = 0; i < a.size(); ++i) a.data.push_back(std::sin(0.37 * i) * 1000.0 + 1.0 / 3.0);
    const NpyArray f64 = parse_npy(serialise_npy(a, NpyDtype::kFloat64));
    EXPECT_EQ(f64.shape, a.shape);
    EXPECT_EQ(f64.dtype, NpyDtype::kFloat64);
    EXPECT_EQ(f64.data, a.data);  // bit exact
    const NpyArray f32 = parse_npy(serialise_npy(a, NpyDtype::kFloat32));
    EXPECT_EQ(f32.dtype, NpyDtype::kFloat32);
    ASSERT_EQ(f32.data.size(), a.data.size());
    for (size_t i = 0; i < a.data.size(); ++i) EXPECT_EQ(f32.data[i], static_cast<double>(static_cast<float>(a.data[i])));
    // Header is padded to 64 bytes, as numpy writes it.
    const std::string bytes = serialise_npy(a, NpyDtype::kFloat32);
    const size_t header_len = static_cast<uint8_t>(bytes[8]) | static_cast<uint8_t>(bytes[9]) << 8;
    EXPECT_EQ((10 + header_len) % 64, 0u);
    EXPECT_EQ(bytes.substr(10, 63), "{'descr': '<f4', 'fortran_order': False, 'shape': (3, 21, 3), }");
    EXPECT_EQ(bytes[10 + header_len - 1], '\n');
    // 1-d and scalar shapes.
    NpyArray v;
    v.shape = {4};
    v.data = {1, 2, 3, 4};
    EXPECT_NE(serialise_npy(v, NpyDtype::kFloat64).find("(4,)"), std::string::npos);
    EXPECT_EQ(parse_npy(serialise_npy(v, NpyDtype::kFloat64)).data, v.data);
    NpyArray s;
    s.data = {7.5};
    const NpyArray s2 = parse_npy(serialise_npy(s, NpyDtype::kFloat64));
    EXPECT_TRUE(s2.shape.empty());
    EXPECT_EQ(s2.data, s.data);
    // Empty arrays.
    NpyArray e;
    e.shape = {0, 21, 3};
    EXPECT_EQ(parse_npy(serialise_npy(e, NpyDtype::kFloat32)).size(), 0u);
    NpyArray bad;
    bad.shape = {2};
    bad.data = {1};
    EXPECT_THROW(serialise_npy(bad, NpyDtype::kFloat32), std::invalid_argument);
}

TEST(Npy, WritesTheSameHeaderBytesAsNumpy) {
    // np.save('a.npy', np.zeros((2, 21, 3))) starts with these 128 bytes (numpy 1.24).
    std::string expected = std::string("\x93NUMPY\x01\x00\x76\x00", 10) +
                           "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 21, 3), }";
    expected.append(127 - expected.size(), ' ');
    expected += '\n';
    NpyArray a;
    a.shape = {2, 21, 3};
    a.data.assign(126, 0.0);
    const std::string bytes = serialise_npy(a, NpyDtype::kFloat64);
    EXPECT_EQ(bytes.substr(0, 128), expected);
    EXPECT_EQ(bytes.size(), 128u + 126u * 8u);
}

TEST(Npy, ReadsBytesAsNumpyWritesThem) {
    // np.save of np.arange(6, dtype='<f4').reshape(2, 3), version 1.0, and the same dict in a
    // version 2.0 header with double quotes and no trailing comma (also valid numpy).
    const std::string v1 = npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }",
                                     floats({0, 1, 2, 3, 4, 5}));
    const NpyArray a = parse_npy(v1);
    EXPECT_EQ(a.shape, (std::vector<size_t>{2, 3}));
    EXPECT_EQ(a.data, (std::vector<double>{0, 1, 2, 3, 4, 5}));
    const std::string v2 = npy_bytes("{\"shape\": (2,3), \"fortran_order\": False, \"descr\": \"<f4\"}",
                                     floats({0, 1, 2, 3, 4, 5}), 2);
    EXPECT_EQ(parse_npy(v2).data, a.data);
    // Fortran order with one dimension of size 1 is still rejected: the flag is what we check.
    EXPECT_NE(error_of(npy_bytes("{'descr': '<f4', 'fortran_order': True, 'shape': (6,), }", floats({0, 1, 2, 3, 4, 5})))
                  .find("'fortran_order'"),
              std::string::npos);
}

TEST(Npy, RejectsMalformedFilesNamingTheField) {
    const std::string ok_payload = floats({1, 2, 3, 4, 5, 6});
    struct Case {
        std::string bytes;
        std::string field;
    };
    const std::vector<Case> cases = {
        {"not an npy file at all", "'magic'"},
        {"", "'magic'"},
        {std::string("\x93NUMPY\x04\x00", 8) + std::string(60, ' '), "'version'"},
        {std::string("\x93NUMPY\x01\x00\xff", 9), "'header'"},
        {std::string("\x93NUMPY\x01\x00\xff\x7f{'descr'", 17), "'header'"},
        {npy_bytes("{'descr': '>f4', 'fortran_order': False, 'shape': (2, 3), }", ok_payload), "'descr'"},
        {npy_bytes("{'descr': '>f8', 'fortran_order': False, 'shape': (3,), }", ok_payload), "'descr'"},
        {npy_bytes("{'descr': '<i4', 'fortran_order': False, 'shape': (2, 3), }", ok_payload), "'descr'"},
        {npy_bytes("{'descr': '<f2', 'fortran_order': False, 'shape': (12,), }", ok_payload), "'descr'"},
        {npy_bytes("{'descr': [('a', '<f4')], 'fortran_order': False, 'shape': (6,), }", ok_payload), "'descr'"},
        {npy_bytes("{'descr': '<f4', 'fortran_order': True, 'shape': (2, 3), }", ok_payload), "'fortran_order'"},
        {npy_bytes("{'descr': '<f4', 'fortran_order': Maybe, 'shape': (2, 3), }", ok_payload), "'fortran_order'"},
        {npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 4), }", ok_payload), "'data'"},
        {npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 2), }", ok_payload), "'data'"},
        {npy_bytes("{'descr': '<f8', 'fortran_order': False, 'shape': (6,), }", ok_payload), "'data'"},
        {npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (2, -3), }", ok_payload), "'shape'"},
        {npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': [2, 3], }", ok_payload), "'shape'"},
        {npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (99999999999, 99999999999, 9999999999), }",
                   ok_payload),
         "'shape'"},
        {npy_bytes("{'descr': '<f4', 'fortran_order': False, }", ok_payload), "'shape'"},
        {npy_bytes("{'fortran_order': False, 'shape': (2, 3), }", ok_payload), "'descr'"},
        {npy_bytes("{'descr': '<f4', 'shape': (2, 3), }", ok_payload), "'fortran_order'"},
        {npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), 'extra': 1}", ok_payload), "'header'"},
        {npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), } trailing", ok_payload), "'header'"},
        {npy_bytes("{'descr': '<f4' 'fortran_order': False, 'shape': (2, 3)}", ok_payload), "'header'"},
        {npy_bytes("['descr', '<f4']", ok_payload), "'header'"},
    };
    for (const Case& c : cases) {
        const std::string msg = error_of(c.bytes);
        EXPECT_NE(msg.find("x.npy"), std::string::npos) << "no error or no file name for case expecting " << c.field
                                                        << ": '" << msg << "'";
        EXPECT_NE(msg.find(c.field), std::string::npos) << "expected field " << c.field << " in '" << msg << "'";
    }
}

TEST(Npy, FilesAreWrittenAtomicallyAndErrorsNameThePath) {
    const std::string dir = test::make_temp_dir("npy");
    const std::string path = dir + "/m.npy";
    NpyArray a;
    a.shape = {2, 2};
    a.data = {1, 2, 3, 4};
    write_npy_file(path, a, NpyDtype::kFloat32);
    EXPECT_EQ(read_npy_file(path).data, a.data);
    EXPECT_THROW(write_npy_file(dir + "/missing/m.npy", a, NpyDtype::kFloat32), InputError);
    try {
        read_npy_file(dir + "/nope.npy");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("nope.npy"), std::string::npos);
    }
    std::filesystem::remove_all(dir);
}

TEST(Npy, MotionAndFeatureConversions) {
    Motion m = make_motion(4, kKitFps);
    for (size_t i = 0; i < m.joints.size(); ++i) m.joints[i] = glm::vec3(i, -2.0f * i, 0.5f * i);
    const NpyArray a = motion_to_npy(m);
    EXPECT_EQ(a.shape, (std::vector<size_t>{4, 21, 3}));
    const Motion back = motion_from_npy(parse_npy(serialise_npy(a, NpyDtype::kFloat64)), kKitFps, "m.npy");
    EXPECT_EQ(back.joints, m.joints);
    EXPECT_EQ(back.fps, kKitFps);
    NpyArray flat = a;
    flat.shape = {4, 63};
    EXPECT_EQ(motion_from_npy(flat, kKitFps, "f.npy").joints, m.joints);
    NpyArray wrong = a;
    wrong.shape = {4, 22, 3};
    wrong.data.resize(4 * 22 * 3);
    EXPECT_THROW(motion_from_npy(wrong, kKitFps, "w.npy"), InputError);
    NpyArray empty;
    empty.shape = {0, 21, 3};
    EXPECT_THROW(motion_from_npy(empty, kKitFps, "e.npy"), InputError);
    NpyArray nan = a;
    nan.data[5] = std::nan("");
    try {
        motion_from_npy(nan, kKitFps, "n.npy");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("n.npy"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos);
    }
    Features f = make_features(3);
    for (size_t i = 0; i < f.values.size(); ++i) f.values[i] = 0.25f * i;
    const NpyArray fa = features_to_npy(f);
    EXPECT_EQ(fa.shape, (std::vector<size_t>{3, 64}));
    EXPECT_EQ(features_from_npy(parse_npy(serialise_npy(fa, NpyDtype::kFloat32)), "f.npy").values, f.values);
    EXPECT_THROW(features_from_npy(a, "a.npy"), InputError);
}

TEST(Npy, BoundedFuzzNeverCrashesOnlyThrowsInputError) {
    // Seeded mutations of valid files (byte flips, truncations, insertions, header edits), for
    // about two seconds: every outcome must be a parsed array or an InputError.
    std::mt19937 rng(20240613);
    NpyArray a;
    a.shape = {5, 21, 3};
    for (size_t i = 0; i < a.size(); ++i) a.data.push_back(0.5 * i);
    const std::vector<std::string> seeds = {
        serialise_npy(a, NpyDtype::kFloat32), serialise_npy(a, NpyDtype::kFloat64),
        npy_bytes("{\"shape\": (2,3), \"fortran_order\": False, \"descr\": \"<f4\"}", floats({0, 1, 2, 3, 4, 5}), 2)};
    const char* tokens[] = {"'", "(", ")", ",", "}", "{", "True", "False", "<f8", ">f4", "9999999999999", ":", "\n", "\\"};
    const auto start = std::chrono::steady_clock::now();
    long iterations = 0, parsed = 0;
    while (std::chrono::steady_clock::now() - start < std::chrono::seconds(2)) {
        std::string b = seeds[rng() % seeds.size()];
        const int edits = 1 + static_cast<int>(rng() % 4);
        for (int e = 0; e < edits && !b.empty(); ++e) {
            const size_t at = rng() % b.size();
            switch (rng() % 5) {
                case 0: b[at] = static_cast<char>(rng()); break;
                case 1: b.resize(at); break;
                case 2: b.insert(at, 1 + rng() % 8, static_cast<char>(rng())); break;
                case 3: b.insert(std::min<size_t>(at, 128), tokens[rng() % (sizeof(tokens) / sizeof(*tokens))]); break;
                default: b.erase(at, 1 + rng() % 16); break;
            }
        }
        try {
            const NpyArray r = parse_npy(b, "fuzz.npy");
            ASSERT_EQ(r.data.size(), r.size());
            ++parsed;
        } catch (const InputError&) {
        }
        ++iterations;
    }
    std::printf("npy fuzz: %ld mutated files, %ld parsed, the rest rejected with InputError\n", iterations, parsed);
    EXPECT_GT(iterations, 1000);
}

}  // namespace
}  // namespace tv
