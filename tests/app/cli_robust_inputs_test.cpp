// Robustness of the command line against odd or hostile inputs, each with the message a user can
// act on (exit 2, naming the file, line, field or flag) or, where the input is merely unusual,
// accepted: a BVH with a UTF-8 byte order mark or old-Mac CR line ends (read), one with a joint
// name twice (refused), an NPY with one absurd coordinate (named as such, not as a zero-length
// bone), a prompt longer than the text encoder's positions, a request too large to decode,
// control characters in a prompt (escaped when echoed), a vocabulary with CRLF line ends (read),
// with a word twice or a size other than config.json says (refused), a 250-byte output name.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "motion/file_io.h"
#include "motion/npy.h"
#include "tests/app/cli_support.h"
#include "tests/test_support.h"

namespace fs = std::filesystem;

namespace tv {
namespace {

// The CLI with a 60 s limit (tests/app/cli_support.h), so a hang fails the test.
int run_cli(const std::string& args, std::string* log) { return test::run_cli_within(60, args, log); }

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
    for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
    return s;
}

class CliRobustInputs : public ::testing::Test {
protected:
    void SetUp() override {
        dir = test::make_temp_dir("cli_robust_inputs");
        std::string log;
        ASSERT_EQ(run_cli("--headless --text \"a person walks forward\" --seed 0 --duration 30f --export " + dir +
                              "/walk.bvh", &log),
                  0)
            << log;
        bvh = read_file(dir + "/walk.bvh");
    }
    std::string dir, bvh;
};

TEST_F(CliRobustInputs, BvhWithByteOrderMarkOrCrLineEndsIsRead) {
    std::string log;
    write_file_atomically(dir + "/bom.bvh", "\xEF\xBB\xBF" + bvh);
    EXPECT_EQ(run_cli("--headless --motion " + dir + "/bom.bvh --info", &log), 0) << log;
    EXPECT_NE(log.find("frames:        30 at 12.5 fps"), std::string::npos) << log;
    write_file_atomically(dir + "/cr.bvh", replace_all(bvh, "\n", "\r"));
    EXPECT_EQ(run_cli("--headless --motion " + dir + "/cr.bvh --info", &log), 0) << log;
    EXPECT_NE(log.find("frames:        30 at 12.5 fps"), std::string::npos) << log;
}

TEST_F(CliRobustInputs, BvhWithAJointNameTwiceIsRefusedNamingBothLines) {
    std::string log;
    const std::string twice = replace_all(bvh, "JOINT Knee.R", "JOINT Knee.L");
    ASSERT_NE(twice, bvh);
    write_file_atomically(dir + "/twice.bvh", twice);
    EXPECT_EQ(run_cli("--headless --motion " + dir + "/twice.bvh --info", &log), 2) << log;
    EXPECT_NE(log.find("twice.bvh:"), std::string::npos) << log;
    EXPECT_NE(log.find("joint name 'Knee.L' again (first on line"), std::string::npos) << log;
}

TEST_F(CliRobustInputs, AnAbsurdCoordinateIsNamedAsSuch) {
    std::string log;
    ASSERT_EQ(run_cli("--headless --motion " + dir + "/walk.bvh --export " + dir + "/walk.npy", &log), 0) << log;
    NpyArray a = read_npy_file(dir + "/walk.npy");
    a.data[3 * 21 * 8 + 3 * 7] = 1e9;  // frame 8 of 100 fps (frame 1 at 12.5), joint 7 (LW), x
    write_npy_file(dir + "/far.npy", a, NpyDtype::kFloat64);
    EXPECT_EQ(run_cli("--headless --motion " + dir + "/far.npy --export " + dir + "/far.glb", &log), 2) << log;
    EXPECT_NE(log.find("is beyond 1e7 units (10 km) of the origin"), std::string::npos) << log;
    EXPECT_EQ(log.find("zero-length bone"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(dir + "/far.glb"));
}

TEST_F(CliRobustInputs, PromptsAndRequestsBeyondTheModelsLimitsExitTwo) {
    std::string log;
    std::string words;
    for (int i = 0; i < 5000; ++i) words += "walks ";
    EXPECT_EQ(run_cli("--headless --text \"a person " + words + "\" --export " + dir + "/long.npy", &log), 2) << log;
    EXPECT_NE(log.find("tokens, more than the 4998 the model's text encoder takes"), std::string::npos) << log;
    EXPECT_EQ(log.find("must match"), std::string::npos) << "a LibTorch message leaked:\n" << log;
    EXPECT_EQ(run_cli("--headless --text \"a person walks\" --samples 1000 --duration 5000f --export " + dir + "/big.npy",
                      &log), 2)
        << log;
    EXPECT_NE(log.find("--samples 1000 x --duration 5000f: 5000000 frames to decode at once"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(dir + "/long.npy"));
    EXPECT_FALSE(fs::exists(dir + "/big.npy"));
}

TEST_F(CliRobustInputs, ControlCharactersOfAPromptAreEscapedWhenEchoed) {
    std::string log;
    EXPECT_EQ(run_cli("--headless --text \"$(printf 'a person zorbles \\033[31mred\\r')\" --export " + dir + "/c.npy", &log), 0)
        << log;
    EXPECT_EQ(log.find('\x1b'), std::string::npos) << log;
    EXPECT_NE(log.find("\\x1b[31mred\\x0d"), std::string::npos) << log;
}

TEST_F(CliRobustInputs, VocabularyChecksNameTheFileAndField) {
    const std::string model = std::string(TEMOS_VIZ_SOURCE_DIR) + "/assets/default-model";
    ASSERT_TRUE(fs::exists(model + "/config.json"));
    const std::string copy = dir + "/model";
    fs::copy(model, copy, fs::copy_options::recursive);
    const std::string vocab = read_file(copy + "/glove_vocab.txt");
    const std::string generate = "--headless --model " + copy + " --text \"a person walks\" --export " + dir + "/v.npy";
    std::string log;
    write_file_atomically(copy + "/glove_vocab.txt", replace_all(vocab, "\n", "\r\n"));  // edited on Windows: still read
    EXPECT_EQ(run_cli(generate, &log), 0) << log;
    const size_t second_line = vocab.find('\n') + 1;
    const std::string first_word = vocab.substr(0, vocab.find('\n'));
    write_file_atomically(copy + "/glove_vocab.txt",
               vocab.substr(0, second_line) + first_word + vocab.substr(vocab.find('\n', second_line)));
    EXPECT_EQ(run_cli(generate, &log), 2) << log;
    EXPECT_NE(log.find("glove_vocab.txt:2: word '" + first_word + "' again (first on line 1)"), std::string::npos) << log;
    write_file_atomically(copy + "/glove_vocab.txt", vocab);
    const std::string words = std::to_string(std::count(vocab.begin(), vocab.end(), '\n'));  // one per line
    write_file_atomically(copy + "/config.json", replace_all(read_file(model + "/config.json"),
                                                             "\"vocab_size\": " + words, "\"vocab_size\": 30000"));
    EXPECT_EQ(run_cli(generate, &log), 2) << log;
    EXPECT_NE(log.find("config.json: text_encoder.glove.vocab_size is 30000, but"), std::string::npos) << log;
}

TEST_F(CliRobustInputs, AnOutputNameOf250BytesIsWritten) {
    std::string log;
    const std::string name = std::string(246, 'n') + ".npy";
    EXPECT_EQ(run_cli("--headless --motion " + dir + "/walk.bvh --export " + dir + "/" + name, &log), 0) << log;
    EXPECT_TRUE(fs::exists(dir + "/" + name)) << log;
}

}  // namespace
}  // namespace tv
