// Tests of tools/convert_temos_checkpoint.py on tiny Lightning-like checkpoints: a conversion that
// model/bundle.h loads, with the dropped buffers gone, and one case per bad input (exit status 2,
// a message naming the file, nothing written). The full official architecture is converted in
// converter_official_test.cpp. Needs Debian's /usr/bin/python3 with python3-torch: the test
// skips with a message when it is missing (the rest of the suite does not need Python).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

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

int convert(const std::string& run, const std::string& stats, const std::string& vocab,
            const std::string& out, std::string* output, const std::string& extra = "") {
    return tv::test::run_command(kPython + " " + kTools + "/convert_temos_checkpoint.py --run '" + run +
                                     "' --stats '" + stats + "' --vocab '" + vocab + "' --out '" + out +
                                     "' " + extra,
                                 output);
}

// Tiny Lightning-like releases (a few tensors of small sizes, a pickled dict subclass from a module
// that does not exist at load time), one per variant: DIR/<name>/{run,stats,vocab.txt}. Each
// variant is Python code run on `sd` (the state dict), `root`, `run`, `stats` before saving (and
// `after()`, when it defines one, after saving). All are written
// by one Python process (importing torch costs seconds), which then runs the converter's main()
// on each when `run_converter` is set and prints "CASE <name> <status> <stderr>".
std::string tiny_releases(const std::string& dir, const std::vector<std::pair<std::string, std::string>>& variants,
                          bool run_converter) {
    std::string cases;
    for (const auto& [name, edit] : variants) cases += "    (" + nlohmann::json(name).dump() + ", " + nlohmann::json(edit).dump() + "),\n";
    const std::string script = dir + "/make.py";
    tv::write_file_atomically(script, R"(
import contextlib, io, os, sys, types, torch
from collections import OrderedDict
top, tools, run_converter = sys.argv[1], sys.argv[2], sys.argv[3] == "1"
sys.modules["lightning_not_installed"] = types.ModuleType("lightning_not_installed")
mod = types.ModuleType("lightning_not_installed.saving"); sys.modules[mod.__name__] = mod
class AttributeDict(dict): pass
AttributeDict.__module__ = mod.__name__; mod.AttributeDict = AttributeDict
CASES = [
)" + cases + R"(]
def make(root, edit):
    vocab_rows = 5
    sd = OrderedDict()
    sd["textencoder.mu_token"] = torch.randn(8)
    sd["textencoder.seqTransEncoder.layers.0.linear1.weight"] = torch.randn(16, 8)
    sd["motionencoder.seqTransEncoder.layers.0.linear1.weight"] = torch.randn(16, 8)
    sd["motiondecoder.seqTransDecoder.layers.0.linear1.weight"] = torch.randn(16, 8)
    sd["motiondecoder.final_layer.weight"] = torch.randn(64, 8)
    sd["textencoder.text_model.embeddings.word_embeddings.weight"] = torch.randn(vocab_rows, 64)
    sd["textencoder.text_model.embeddings.position_embeddings.weight"] = torch.randn(12, 64)
    sd["textencoder.text_model.embeddings.position_ids"] = torch.arange(12)[None]
    sd["textencoder.text_model.transformer.layer.0.ffn.lin1.weight"] = torch.randn(128, 64)
    sd["_losses.losses_train.total"] = torch.tensor(0.0)
    run = os.path.join(root, "run"); os.makedirs(os.path.join(run, "checkpoints"), exist_ok=True)
    stats = os.path.join(root, "stats"); os.makedirs(stats, exist_ok=True)
    torch.save(torch.zeros(64), os.path.join(stats, "jfeats_mean.pt"))
    torch.save(torch.ones(64), os.path.join(stats, "jfeats_std.pt"))
    with open(os.path.join(root, "vocab.txt"), "w") as f:
        f.write("[PAD]\n[UNK]\n[CLS]\n[SEP]\nwalk\n")
    ns = dict(sd=sd, root=root, run=run, stats=stats, torch=torch, os=os)
    exec(edit, ns)
    torch.save({"epoch": 3, "global_step": 9, "state_dict": ns["sd"],
                "hyper_parameters": AttributeDict(latent_dim=8, modelname="temos")},
               os.path.join(run, "checkpoints", "last.ckpt"))
    if "after" in ns:
        ns["after"]()
    return run, stats
for name, edit in CASES:
    root = os.path.join(top, name)
    run, stats = make(root, edit)
    if run_converter:
        sys.path.insert(0, tools)
        import convert_temos_checkpoint as c
        if name == "norun":
            run = os.path.join(root, "nope")
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            rc = c.main(["--run", run, "--stats", stats, "--vocab", os.path.join(root, "vocab.txt"),
                         "--out", os.path.join(root, "bundle")])
        print("CASE", name, rc, err.getvalue().replace("\n", " "))
)");
    std::string out;
    const int rc = tv::test::run_command(kPython + " " + script + " " + dir + " " + kTools + " " +
                                             (run_converter ? "1" : "0"),
                                         &out);
    EXPECT_EQ(rc, 0) << out;
    return out;
}

TEST(Converter, TinyCheckpointConvertsAndDropsBuffers) {
    REQUIRE_TORCH();
    const std::string dir = tv::test::make_temp_dir("tiny");
    tiny_releases(dir, {{"ok", ""}}, false);
    const std::string root = dir + "/ok";
    std::string out;
    ASSERT_EQ(convert(root + "/run", root + "/stats", root + "/vocab.txt", root + "/bundle", &out, "--verbose"), 0)
        << out;
    EXPECT_NE(out.find("stand-ins for: lightning_not_installed.saving.AttributeDict"), std::string::npos) << out;
    const tv::ModelBundle b = tv::load_bundle(root + "/bundle");
    EXPECT_EQ(b.config.architecture.latent_dim, 8);
    EXPECT_EQ(b.config.architecture.ff_size, 16);
    EXPECT_EQ(b.config.architecture.num_heads, 4);
    EXPECT_EQ(b.config.text_encoder.distilbert.vocab_size, 5);
    EXPECT_EQ(b.config.text_encoder.distilbert.num_heads, 1);
    EXPECT_EQ(b.config.features.std, std::vector<float>(64, 1.0f));
    EXPECT_NE(b.config.provenance.find("epoch 3, step 9"), std::string::npos) << b.config.provenance;
    EXPECT_EQ(b.weights.tensors().size(), 8u); // 10 minus position_ids and the loss accumulator
    EXPECT_EQ(b.weights.find("textencoder.text_model.embeddings.position_ids"), nullptr);
    EXPECT_EQ(b.weights.find("_losses.losses_train.total"), nullptr);
    EXPECT_EQ(b.weights.at("motiondecoder.final_layer.weight").shape, (std::vector<std::int64_t>{64, 8}));
    EXPECT_EQ(tv::read_file(b.file_for_role("vocab")), tv::read_file(root + "/vocab.txt"));

    // the command line: an existing bundle is not overwritten without --force (exit status 2)
    EXPECT_EQ(convert(root + "/run", root + "/stats", root + "/vocab.txt", root + "/bundle", &out), 2);
    EXPECT_NE(out.find("exists and is not empty (pass --force"), std::string::npos) << out;
}

TEST(Converter, BadInputsExitTwoNamingTheFile) {
    REQUIRE_TORCH();
    const std::string dir = tv::test::make_temp_dir("bad");
    const std::vector<std::pair<std::string, std::string>> variants = {
        {"garbage", "after = lambda: open(os.path.join(run, 'checkpoints', 'last.ckpt'), 'w').write('junk')"},
        {"nan", "sd['motiondecoder.final_layer.weight'][3, 2] = float('nan')"},
        {"notemos", "del sd['textencoder.mu_token']"},
        {"amass", "sd['motiondecoder.final_layer.weight'] = torch.randn(63, 8)"},
        {"vocab", "open(os.path.join(root, 'vocab.txt'), 'w').write('[PAD]\\n[UNK]\\n[CLS]\\n[SEP]\\n')"},
        {"stats", "os.remove(os.path.join(stats, 'jfeats_std.pt'))"},
        {"badstd", "torch.save(torch.zeros(64), os.path.join(stats, 'jfeats_std.pt'))"},
        {"shortmean", "torch.save(torch.zeros(63), os.path.join(stats, 'jfeats_mean.pt'))"},
        {"pe", "sd['motiondecoder.sequence_pos_encoding.pe'] = torch.randn(50, 1, 8)"},
        {"intweight", "sd['textencoder.mu_token'] = torch.arange(8)"},
        {"norun", ""}, // the driver points --run at a missing directory
    };
    const std::string out = tiny_releases(dir, variants, true);
    auto expect_case = [&](const std::string& name, const std::string& message) {
        const std::size_t at = out.find("CASE " + name + " ");
        ASSERT_NE(at, std::string::npos) << out;
        const std::string line = out.substr(at, out.find('\n', at) - at);
        EXPECT_NE(line.find("CASE " + name + " 2 convert_temos_checkpoint: error: "), std::string::npos) << line;
        EXPECT_NE(line.find(message), std::string::npos) << line;
        // nothing is written for a bad input
        EXPECT_FALSE(std::ifstream(dir + "/" + name + "/bundle/weights.safetensors").good()) << name;
    };
    expect_case("garbage", "garbage/run/checkpoints/last.ckpt: not a torch zip archive");
    expect_case("nan", "tensor 'motiondecoder.final_layer.weight' has a non-finite value at index [3, 2]");
    expect_case("notemos", "tensor 'textencoder.mu_token' missing: not a TEMOS kit-mmm-xyz checkpoint");
    expect_case("amass", "the decoder outputs 63 features per frame");
    expect_case("vocab", "vocab/vocab.txt: 4 tokens, but the checkpoint's DistilBERT has 5 word embeddings");
    expect_case("stats", "stats/stats/jfeats_std.pt: missing");
    expect_case("badstd", "badstd/stats/jfeats_std.pt: has values <= 0");
    expect_case("shortmean", "shortmean/stats/jfeats_mean.pt: has shape [63], expected [64]");
    expect_case("pe", "tensor 'motiondecoder.sequence_pos_encoding.pe' differs from the sinusoidal table");
    expect_case("norun", "norun/nope: not a directory");
    expect_case("intweight", "tensor 'textencoder.mu_token' has dtype torch.int64, expected a float tensor");
}

}  // namespace
