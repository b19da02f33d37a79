// End-to-end test of tools/convert_temos_checkpoint.py on a fake official release in the release's
// layout and file names (pretrained_models/kit-mmm-xyz/3l49g7hv/{checkpoints/last.ckpt,
// .hydra/config.yaml}, deps/transforms/joints2jfeats/rifke/kit-mmm-xyz/jfeats_{mean,std}.pt): random
// weights of the full kit-mmm-xyz architecture under the official names, written by
// tools/temos_reference.py as a Lightning-style last.ckpt with a pickled object of a class that
// does not exist at load time, and the release's own statistics files when ../shared/data has them. The bundle must hold exactly the tensors the network expects
// (model/temos_net.h), with the checkpoint's values. Needs Debian's /usr/bin/python3 with
// python3-torch: the test skips with a message when it is missing (the rest of the suite does not need Python).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "model/bundle.h"
#include "model/temos_net.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "tests/model/python_tools_support.h"
#include "tests/test_support.h"

namespace {

using tv::test::kPython;
using tv::test::kTools;
using tv::test::vocab_path;

// The whole official architecture: every tensor the network expects, nothing else, values intact.
TEST(ConverterOfficial, FakeOfficialReleaseGivesACompleteBundle) {
    REQUIRE_TORCH();
    const std::string vocab = vocab_path();
    TV_REQUIRE_DATA(vocab, "BERT vocab.txt");
    const std::string dir = tv::test::make_temp_dir("official");
    const std::string names[] = {"motiondecoder.final_layer.weight", "textencoder.mu_token",
                                 "textencoder.text_model.transformer.layer.5.ffn.lin2.bias"};
    // One Python process (torch imports are slow): write the fake release, run the converter's
    // main() on it, then print sums of a few tensors of the original checkpoint.
    const std::string script = dir + "/drive.py";
    tv::write_file_atomically(script, R"(
import os, shutil, sys, torch, types
dir, tools, vocab, fixtures = sys.argv[1:5]
sys.path.insert(0, tools)
import temos_reference as r, convert_temos_checkpoint as c
r.make_checkpoint(types.SimpleNamespace(out=dir, seed=1234))
run = dir + "/pretrained_models/kit-mmm-xyz/3l49g7hv"
stats = dir + "/deps/transforms/joints2jfeats/rifke/kit-mmm-xyz"
# The release's own statistics files under their release names, when the fixtures are there.
if os.path.isdir(fixtures):
    for name in ("jfeats_mean.pt", "jfeats_std.pt"):
        shutil.copyfile(os.path.join(fixtures, "kit-mmm-xyz-" + name), os.path.join(stats, name))
mean, std = torch.load(stats + "/jfeats_mean.pt"), torch.load(stats + "/jfeats_std.pt")
print("STATS", repr(float(mean[0])), repr(float(std[63])))
rc = c.main(["--run", run, "--stats", stats, "--vocab", vocab, "--out", dir + "/bundle"])
if rc:
    sys.exit(rc)
sd = r.load_checkpoint_state(run + "/checkpoints/last.ckpt")
print("SUMS", " ".join(repr(float(sd[n].double().sum())) for n in sys.argv[5:]))
)");
    std::string out;
    const std::string fixtures = tv::test::shared_data_dir().empty()
                                     ? std::string("none")
                                     : tv::test::shared_data_dir() + "/fixtures/temos";
    ASSERT_EQ(tv::test::run_command(kPython + " " + script + " " + dir + " " + kTools + " " + vocab + " " + fixtures +
                                        " " + names[0] + " " + names[1] + " " + names[2],
                                    &out),
              0)
        << out;
    const tv::ModelBundle b = tv::load_bundle(dir + "/bundle");
    const tv::TemosArch arch = tv::temos_arch_from_config(b.config);
    EXPECT_NO_THROW(tv::check_tensors(b.weights, tv::temos_expected_tensors(arch)));
    EXPECT_EQ(b.weights.tensors().size(), tv::temos_expected_tensors(arch).size());
    std::int64_t params = 0;
    for (const tv::TensorInfo& t : b.weights.tensors()) params += t.numel();
    EXPECT_EQ(params, 16028736 + 66362880); // the release's kit-mmm-xyz: trainable + DistilBERT
    // The statistics are the files' (the release's own when the fixtures are there).
    ASSERT_NE(out.find("STATS "), std::string::npos) << out;
    std::istringstream stats(out.substr(out.find("STATS ") + 6));
    double mean0 = 0, std63 = 0;
    stats >> mean0 >> std63;
    EXPECT_NEAR(b.config.features.mean[0], mean0, 1e-4 * (1 + std::abs(mean0)));
    EXPECT_NEAR(b.config.features.std[63], std63, 1e-4 * (1 + std::abs(std63)));

    // Values are the checkpoint's.
    ASSERT_NE(out.find("SUMS "), std::string::npos) << out;
    std::istringstream sums(out.substr(out.find("SUMS ") + 5));
    for (const std::string& n : names) {
        double expected = 0;
        sums >> expected;
        double sum = 0;
        for (float v : b.weights.to_float32(b.weights.at(n))) sum += v;
        EXPECT_NEAR(sum, expected, 1e-9 * (1.0 + std::abs(expected))) << n;
    }
    // The fake release and the bundle are 660 MB: do not leave them in /tmp when all went well.
    if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

}  // namespace
