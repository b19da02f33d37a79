// decoder_test.cpp: the TEMOS network modules and the inference API, without Python.
//
// Checks the architecture facts of the TEMOS release (parameter counts, names = checkpoint names,
// positional encoding values), the single-memory-token property of the decoder's cross-attention,
// that the fast inference paths equal the general (training) paths, key-padding invariance,
// train/eval behaviour, and the API's input validation on a tiny bundle written here.
#include <cmath>
#include <map>
#include <fstream>
#include <set>

#include <torch/torch.h>

#include "model/bundle.h"
#include "model/safetensors.h"
#include "model/temos.h"
#include "model/temos_net.h"
#include "model/temos_net_torch.h"
#include "motion/error.h"
#include "motion/features.h"
#include "tests/test_support.h"

namespace {

using tv::TemosArch;

double max_abs_diff(const torch::Tensor& a, const torch::Tensor& b) {
    return (a - b).abs().max().item<double>();
}

TemosArch tiny_arch() {
    TemosArch a;
    a.latent_dim = 16;
    a.ff_size = 32;
    a.num_layers = 2;
    a.num_heads = 4;
    a.max_positions = 5000;
    a.text_width = 12;
    a.bert.vocab_size = 12;
    a.bert.dim = 12;
    a.bert.num_layers = 1;
    a.bert.num_heads = 2;
    a.bert.hidden_dim = 24;
    a.bert.max_positions = 32;
    return a;
}

TEST(TemosNet, ParameterCountsMatchTheReference) {
    const auto c = tv::temos_param_counts(TemosArch{});
    EXPECT_EQ(c.encoder_layer, 789760);
    EXPECT_EQ(c.decoder_layer, 1053440);
    EXPECT_EQ(c.text_head, 4935936);
    EXPECT_EQ(c.motion_encoder, 4755712);
    EXPECT_EQ(c.motion_decoder, 6337088);
    EXPECT_EQ(c.trainable, 16028736);
    EXPECT_EQ(c.text_backbone, 66362880);

    // The modules have exactly the tensors of the list (names and shapes) and the same counts.
    torch::NoGradGuard no_grad;
    tv::net::TemosNet net(TemosArch{});
    std::map<std::string, std::vector<int64_t>> module;
    int64_t total = 0, trainable = 0;
    for (const auto& p : net->named_parameters()) {
        module[p.key()] = p.value().sizes().vec();
        total += p.value().numel();
        if (p.value().requires_grad()) trainable += p.value().numel();
    }
    EXPECT_EQ(total, 16028736 + 66362880);
    EXPECT_EQ(trainable, 16028736) << "DistilBERT must be frozen";
    const auto specs = tv::temos_expected_tensors(TemosArch{});
    EXPECT_EQ(specs.size(), module.size());
    for (const auto& s : specs) {
        auto it = module.find(s.name);
        ASSERT_NE(it, module.end()) << "module lacks " << s.name;
        EXPECT_EQ(it->second, s.shape) << s.name;
    }
    // A few names straight from the official checkpoint's state_dict.
    for (const char* name : {"textencoder.text_model.embeddings.word_embeddings.weight",
                             "textencoder.text_model.transformer.layer.5.ffn.lin2.bias",
                             "textencoder.text_model.transformer.layer.0.attention.q_lin.weight",
                             "textencoder.projection.1.weight", "textencoder.mu_token",
                             "textencoder.seqTransEncoder.layers.5.self_attn.in_proj_weight",
                             "motionencoder.skel_embedding.weight",
                             "motiondecoder.seqTransDecoder.layers.3.multihead_attn.out_proj.bias",
                             "motiondecoder.seqTransDecoder.layers.0.norm3.weight", "motiondecoder.final_layer.bias"})
        EXPECT_TRUE(module.count(name)) << name;
}

TEST(TemosNet, PositionalEncodingIsInterleavedSinusoid) {
    auto pe = tv::net::positional_encoding_table(5000, 256);
    ASSERT_EQ(pe.sizes().vec(), (std::vector<int64_t>{5000, 256}));
    auto a = pe.accessor<float, 2>();
    for (int c = 0; c < 256; ++c) EXPECT_EQ(a[0][c], c % 2 == 0 ? 0.0f : 1.0f);
    for (int p : {1, 7, 100, 4999})
        for (int c : {0, 1, 2, 3, 100, 101, 254, 255}) {
            const double w = std::exp(-(2.0 * (c / 2)) * std::log(10000.0) / 256.0);
            const double expected = c % 2 == 0 ? std::sin(p * w) : std::cos(p * w);
            EXPECT_NEAR(a[p][c], expected, 2e-3 * std::max(1.0, p / 1000.0)) << p << "," << c;
            EXPECT_FLOAT_EQ(a[p][c], tv::temos_positional_encoding(p, c, 256)) << p << "," << c;
        }
}

TEST(TemosNet, CrossAttentionToOneMemoryTokenIsTheSameForEveryFrame) {
    torch::manual_seed(3);
    torch::NoGradGuard no_grad;
    tv::net::MultiheadAttention mha(256, 4, 0.1);
    mha->eval();
    torch::nn::init::normal_(mha->in_proj_bias, 0, 0.1);
    const int64_t B = 3, T = 17, D = 256, H = 4, hd = 64;
    auto queries = torch::randn({B, T, D});  // arbitrary, different per frame
    auto z = torch::randn({B, D});
    // Full scaled-dot-product attention over the single key, written out.
    auto q = torch::linear(queries, mha->in_proj_weight.slice(0, 0, D), mha->in_proj_bias.slice(0, 0, D));
    auto k = torch::linear(z, mha->in_proj_weight.slice(0, D, 2 * D), mha->in_proj_bias.slice(0, D, 2 * D));
    auto v = torch::linear(z, mha->in_proj_weight.slice(0, 2 * D), mha->in_proj_bias.slice(0, 2 * D));
    auto scores = torch::matmul(q.view({B, T, H, hd}).transpose(1, 2), k.view({B, H, hd, 1})) / 8.0;  // [B,H,T,1]
    auto weights = torch::softmax(scores, -1);
    EXPECT_LT(max_abs_diff(weights, torch::ones_like(weights)), 1e-7);
    auto ctx = torch::matmul(weights, v.view({B, H, 1, hd})).transpose(1, 2).reshape({B, T, D});
    auto full = mha->out_proj(ctx);
    // Every frame equals frame 0, and equals the shortcut out_proj(W_v z + b_v).
    EXPECT_LT(max_abs_diff(full, full.select(1, 0).unsqueeze(1).expand({B, T, D})), 1e-5);
    auto shortcut = mha->single_memory(z, T);
    ASSERT_EQ(shortcut.dim(), 2);
    EXPECT_LT(max_abs_diff(full, shortcut.unsqueeze(1).expand({B, T, D})), 1e-5);
}

TEST(TemosNet, FastDecoderEqualsTheGeneralPath) {
    torch::manual_seed(5);
    tv::net::MotionDecoder dec(TemosArch{});
    dec->eval();
    auto z = torch::randn({4, 256});
    c10::InferenceMode guard;
    auto fast = dec->decode_same_length(z, 40);
    auto general = dec->forward(z, torch::ones({4, 40}, torch::kBool));
    EXPECT_LT(max_abs_diff(fast, general), 1e-5);
    // Batched decoding equals one-by-one decoding.
    auto single = dec->decode_same_length(z.slice(0, 2, 3), 40);
    EXPECT_LT(max_abs_diff(fast.slice(0, 2, 3), single), 1e-5);
}

TEST(TemosNet, KeptFirstBlocksGiveTheSameMotionsAtEveryLength) {
    TemosArch arch;
    arch.latent_dim = 32;
    arch.ff_size = 64;
    arch.num_layers = 2;
    torch::manual_seed(7);
    tv::net::MotionDecoder dec(arch);
    torch::manual_seed(7);
    tv::net::MotionDecoder fresh(arch);  // the same weights, nothing kept
    dec->eval();
    fresh->eval();
    auto z = torch::randn({2, 32});
    c10::InferenceMode guard;
    std::map<int64_t, torch::Tensor> uncached;
    const std::vector<int64_t> lengths = {40, 50, 40, 1500, 2000, 700, 50, 40};  // more rows than are kept
    for (int64_t t : lengths) uncached[t] = dec->decode_same_length(z, t);
    dec->keep_first_block_per_length();
    for (int64_t t : lengths) EXPECT_EQ(max_abs_diff(dec->decode_same_length(z, t), uncached[t]), 0.0) << t << " frames";
    // bf16 forgets the kept blocks: its results equal the uncached bf16 decoder's.
    dec->set_bf16(true);
    fresh->set_bf16(true);
    EXPECT_EQ(max_abs_diff(dec->decode_same_length(z, 40), fresh->decode_same_length(z, 40)), 0.0);
}

TEST(TemosNet, LatentFilmStartsAsTheReleaseDecoderAndThenDependsOnZPerFrame) {
    TemosArch arch = tiny_arch();
    torch::manual_seed(3);
    tv::net::MotionDecoder plain(arch);
    arch.decoder_query_film = true;
    torch::manual_seed(3);
    tv::net::MotionDecoder film(arch);  // the same seed draws the same weights for the shared layers
    // One more tensor, [2D, D], listed in the module's order.
    const auto specs = tv::temos_expected_tensors(arch, false);
    std::vector<std::string> listed, registered;
    for (const auto& s : specs)
        if (s.name.rfind("motiondecoder.", 0) == 0) listed.push_back(s.name.substr(14));
    for (const auto& p : film->named_parameters()) registered.push_back(p.key());
    EXPECT_EQ(listed, registered);
    EXPECT_EQ(film->query_film->weight.sizes(), (std::vector<int64_t>{32, 16}));
    EXPECT_EQ(tv::temos_param_counts(arch).motion_decoder - tv::temos_param_counts(tiny_arch()).motion_decoder,
              32 * 16 + 32);

    plain->eval();
    film->eval();
    auto z = torch::randn({3, 16});
    c10::InferenceMode guard;
    // Zero-initialised modulation: exactly the release's decoder.
    EXPECT_LT(max_abs_diff(film->decode_same_length(z, 30), plain->decode_same_length(z, 30)), 1e-6);
    // Trained (here: random) modulation: the fast path equals the general one, batched equals
    // one by one, and the motion now differs from the release decoder's.
    film->query_film->weight.normal_(0.0, 0.5);
    film->query_film->bias.normal_(0.0, 0.5);
    auto fast = film->decode_same_length(z, 30);
    EXPECT_LT(max_abs_diff(fast, film->forward(z, torch::ones({3, 30}, torch::kBool))), 1e-5);
    EXPECT_LT(max_abs_diff(fast.slice(0, 1, 2), film->decode_same_length(z.slice(0, 1, 2), 30)), 1e-5);
    EXPECT_GT(max_abs_diff(fast, plain->decode_same_length(z, 30)), 1e-2);
}

TEST(TemosNet, LatentTempoStartsAsTheFilmDecoderAndRunsTheEncodingAtItsTempo) {
    TemosArch arch = tiny_arch();
    arch.decoder_query_film = true;
    torch::manual_seed(4);
    tv::net::MotionDecoder film(arch);
    arch.decoder_query_tempo = true;
    torch::manual_seed(4);
    tv::net::MotionDecoder tempo(arch);
    // One more Linear D -> 1, listed in the module's order.
    std::vector<std::string> listed, registered;
    for (const auto& s : tv::temos_expected_tensors(arch, false))
        if (s.name.rfind("motiondecoder.", 0) == 0) listed.push_back(s.name.substr(14));
    for (const auto& p : tempo->named_parameters()) registered.push_back(p.key());
    EXPECT_EQ(listed, registered);
    EXPECT_EQ(listed.back(), "query_tempo.bias");

    film->eval();
    tempo->eval();
    auto z = torch::randn({3, 16});
    c10::InferenceMode guard;
    // Zero-initialised tempo 1: exactly the film decoder (here with a random modulation).
    film->query_film->weight.normal_(0.0, 0.5);
    tempo->query_film->weight.copy_(film->query_film->weight);
    EXPECT_LT(max_abs_diff(tempo->decode_same_length(z, 30), film->decode_same_length(z, 30)), 1e-6);

    // A tempo that depends on z: each sample's queries are the encoding at t * r(z), r within
    // 0.5..2; at r = 1.5 frame 2 holds the encoding of position 3.
    tempo->query_tempo->weight.normal_(0.0, 1.0);
    const auto r = torch::exp(tempo->log_tempo(z));  // [3, 1]
    ASSERT_EQ(r.sizes(), (std::vector<int64_t>{3, 1}));
    EXPECT_GT(r.max().item<double>() - r.min().item<double>(), 0.05) << r;
    EXPECT_TRUE((r >= 0.5).all().item<bool>() && (r <= 2.0).all().item<bool>()) << r;
    tempo->query_film->weight.zero_();
    const auto q = tempo->time_queries(z, 12);  // [3, 12, 16]
    const auto table = tv::net::positional_encoding_table(100, 16);
    for (int64_t b = 0; b < 3; ++b)
        for (int64_t t = 0; t < 12; ++t) {
            const auto at = tv::net::sinusoidal_encoding(torch::full({1}, t * r[b][0].item<float>()), 16)[0];
            EXPECT_LT(max_abs_diff(q[b][t], at), 1e-5) << b << " " << t;
        }
    tempo->query_tempo->weight.zero_();
    tempo->query_tempo->bias.fill_(std::atanh(std::log(1.5) / std::log(2.0)));
    EXPECT_LT(max_abs_diff(tempo->time_queries(z, 12)[1][2], table[3]), 1e-5);
    // The fast path equals the general one at a z-dependent tempo.
    tempo->query_tempo->weight.normal_(0.0, 1.0);
    EXPECT_LT(max_abs_diff(tempo->decode_same_length(z, 20), tempo->forward(z, torch::ones({3, 20}, torch::kBool))),
              1e-5);
}

TEST(TemosNet, KeyPaddingMasksMakePaddingInvisible) {
    torch::manual_seed(6);
    tv::TemosArch arch;
    tv::net::MotionDecoder dec(arch);
    tv::net::MotionEncoder enc(arch);
    dec->eval();
    enc->eval();
    c10::InferenceMode guard;
    auto z = torch::randn({2, 256});
    auto valid = tv::net::lengths_to_valid(torch::tensor({25, 9}), 25);
    auto padded = dec->forward(z, valid);
    auto alone = dec->forward(z.slice(0, 1, 2), torch::ones({1, 9}, torch::kBool));
    EXPECT_LT(max_abs_diff(padded.slice(0, 1, 2).slice(1, 0, 9), alone), 1e-5);
    EXPECT_EQ(padded.slice(0, 1, 2).slice(1, 9).abs().max().item<float>(), 0.0f) << "padded frames must be 0";

    auto feats = torch::randn({2, 25, 64});
    auto d = enc->forward(feats, valid);
    auto d1 = enc->forward(feats.slice(0, 1, 2).slice(1, 0, 9));
    EXPECT_LT(max_abs_diff(d.mu.slice(0, 1, 2), d1.mu), 1e-5);
    EXPECT_LT(max_abs_diff(d.logvar.slice(0, 1, 2), d1.logvar), 1e-5);
}

TEST(TemosNet, TrainModeHasDropoutAndGradientsEvalIsDeterministic) {
    torch::manual_seed(8);
    TemosArch arch = tiny_arch();
    tv::net::TemosNet net(arch);
    auto z = torch::randn({2, arch.latent_dim});
    auto valid = tv::net::lengths_to_valid(torch::tensor({12, 7}), 12);
    net->train();
    auto a = net->motiondecoder->forward(z, valid);
    auto b = net->motiondecoder->forward(z, valid);
    EXPECT_GT(max_abs_diff(a, b), 1e-4) << "dropout should be active in train mode";
    a.pow(2).sum().backward();
    for (const auto& p : net->motiondecoder->named_parameters()) {
        ASSERT_TRUE(p.value().grad().defined()) << p.key();
        EXPECT_GT(p.value().grad().abs().sum().item<double>(), 0.0) << p.key();
    }
    auto ids = torch::tensor({{2, 5, 6, 3}, {2, 7, 3, 0}});
    auto tvalid = torch::tensor({{true, true, true, true}, {true, true, true, false}});
    auto dist = net->textencoder->forward(ids, tvalid);
    (dist.mu.sum() + dist.logvar.sum()).backward();
    EXPECT_TRUE(net->textencoder->mu_token.grad().defined());
    for (const auto& p : net->textencoder->text_model->parameters()) EXPECT_FALSE(p.grad().defined());
    net->eval();
    torch::NoGradGuard no_grad;
    EXPECT_EQ(max_abs_diff(net->motiondecoder->forward(z, valid), net->motiondecoder->forward(z, valid)), 0.0);
}

// ---- the API on a tiny bundle -------------------------------------------------------------------

std::string write_tiny_bundle(const std::string& name, double text_sigma_scale = 1.0) {
    const std::string dir = tv::test::make_temp_dir(name);
    TemosArch arch = tiny_arch();
    torch::manual_seed(11);
    tv::net::TemosNet net(arch);
    tv::SafeTensorsWriter w;
    std::vector<torch::Tensor> keep;
    for (const auto& p : net->named_parameters()) {
        auto t = p.value().detach().contiguous();
        keep.push_back(t);
        w.add_f32(p.key(), t.sizes().vec(), t.data_ptr<float>());
    }
    tv::BundleConfig c;
    c.architecture.latent_dim = 16;
    c.architecture.ff_size = 32;
    c.architecture.num_layers = 2;
    c.architecture.num_heads = 4;
    c.text_encoder.distilbert.vocab_size = 12;
    c.text_encoder.distilbert.dim = 12;
    c.text_encoder.distilbert.num_layers = 1;
    c.text_encoder.distilbert.num_heads = 2;
    c.text_encoder.distilbert.hidden_dim = 24;
    c.text_encoder.distilbert.max_positions = 32;
    c.text_encoder.files = {{"vocab", "vocab.txt"}};
    const auto& stats = tv::official_kit_stats();
    c.features.mean.assign(stats.mean.begin(), stats.mean.end());
    c.features.std.assign(stats.std.begin(), stats.std.end());
    c.provenance = "random weights (decoder_test)";
    c.sampling.text_sigma_scale = text_sigma_scale;
    tv::write_bundle(dir, c, w);
    std::ofstream(dir + "/vocab.txt") << "[PAD]\n[UNK]\n[CLS]\n[SEP]\na\nperson\nwalks\nforward\nruns\n.\n##s\nrun\n";
    return dir;
}

TEST(TemosApi, GeneratesStackableSeededSamples) {
    auto model = tv::Temos::load(write_tiny_bundle("tiny_api"));
    tv::GenerateOptions o;
    o.samples = 3;
    o.seed = 4;
    o.frames = 30;
    auto m = model->generate("a person walks forward", o).motions;
    ASSERT_EQ(m.size(), 3u);
    for (size_t i = 0; i < m.size(); ++i) {
        EXPECT_EQ(m[i].frames(), 30);
        EXPECT_FLOAT_EQ(m[i].fps, 12.5f);
        EXPECT_EQ(m[i].provenance.text, "a person walks forward");
        EXPECT_EQ(m[i].provenance.seed, 4);
        EXPECT_EQ(m[i].provenance.sample_index, static_cast<int>(i));
        for (const auto& j : m[i].joints) ASSERT_TRUE(std::isfinite(j.x) && std::isfinite(j.y) && std::isfinite(j.z));
    }
    EXPECT_NE(m[0].joints[40].x, m[1].joints[40].x) << "samples must differ";
    // Same seed, same motions; sample 0 of N equals sample 0 of 1 (rows of one eps matrix).
    auto again = model->generate("a person walks forward", o).motions;
    EXPECT_EQ(again[2].joints[100].y, m[2].joints[100].y);
    o.samples = 1;
    auto first = model->generate("a person walks forward", o).motions;
    EXPECT_NEAR(first[0].joints[100].y, m[0].joints[100].y, 1e-3);
    // Mean mode: z = mu, one motion whatever the sample count.
    o.mean = true;
    o.samples = 2;
    auto mean = model->generate("a person walks forward", o).motions;
    ASSERT_EQ(mean.size(), 1u);
    EXPECT_EQ(mean[0].provenance.seed, -1);
    auto mu_motion = model->decode({model->encode_text("a person walks forward").latent.mu}, 30);
    EXPECT_NEAR(mean[0].joints[50].z, mu_motion[0].joints[50].z, 1e-4);
    // The pieces compose: generate == decode(sample_latents(encode_text)).
    tv::SampleOptions so;
    so.samples = 3;
    so.seed = 4;
    auto z = model->sample_latents(model->encode_text("a person walks forward").latent, so);
    auto d = model->decode(z, 30);
    EXPECT_NEAR(d[1].joints[77].x, m[1].joints[77].x, 1e-4);
}

TEST(TemosApi, TextSigmaScaleWidensTextEncodingsAndNotMotions) {
    auto plain = tv::Temos::load(write_tiny_bundle("tiny_sigma1"));
    auto wide = tv::Temos::load(write_tiny_bundle("tiny_sigma2", 2.0));
    EXPECT_NE(wide->summary().find("text sigma x2;"), std::string::npos) << wide->summary();
    const auto a = plain->encode_text("a person walks"), b = wide->encode_text("a person walks");
    const auto batch = wide->encode_texts({"a person runs", "a person walks"});
    ASSERT_EQ(a.latent.sigma.size(), 16u);
    for (size_t d = 0; d < a.latent.sigma.size(); ++d) {
        EXPECT_FLOAT_EQ(b.latent.mu[d], a.latent.mu[d]);
        EXPECT_FLOAT_EQ(b.latent.sigma[d], 2 * a.latent.sigma[d]);
        EXPECT_NEAR(b.latent.logvar[d], a.latent.logvar[d] + 2 * std::log(2.0), 1e-5);
        EXPECT_NEAR(batch[1].latent.sigma[d], b.latent.sigma[d], 1e-5);
    }
    // fact 1 of the wide bundle draws what fact 2 of the plain one draws.
    tv::GenerateOptions o;
    o.samples = 2;
    o.seed = 3;
    o.frames = 12;
    const auto wide_motions = wide->generate("a person walks", o).motions;
    o.fact = 2;
    const auto plain_motions = plain->generate("a person walks", o).motions;
    for (size_t i = 0; i < wide_motions.size(); ++i)
        for (size_t j = 0; j < wide_motions[i].joints.size(); ++j) {
            EXPECT_NEAR(wide_motions[i].joints[j].x, plain_motions[i].joints[j].x, 1e-3);
            EXPECT_NEAR(wide_motions[i].joints[j].z, plain_motions[i].joints[j].z, 1e-3);
        }
    // Motions are encoded as trained.
    const auto motion = plain_motions[0];
    const auto m_plain = plain->encode_motion(motion), m_wide = wide->encode_motion(motion);
    for (size_t d = 0; d < m_plain.sigma.size(); ++d) EXPECT_FLOAT_EQ(m_wide.sigma[d], m_plain.sigma[d]);
}

TEST(TemosApi, InterpolationEndsAtItsEndpoints) {
    auto model = tv::Temos::load(write_tiny_bundle("tiny_interp"));
    tv::InterpolationOptions o;
    o.steps = 4;
    o.frames = 20;
    o.use_mean = true;
    auto a = tv::LatentEndpoint::from_text("a person walks");
    auto b = tv::LatentEndpoint::from_text("a person runs");
    auto path = model->interpolate(a, b, o).motions;
    ASSERT_EQ(path.size(), 4u);
    auto ea = model->encode_text("a person walks"), eb = model->encode_text("a person runs");
    auto ends = model->decode({ea.latent.mu, eb.latent.mu}, 20);
    EXPECT_NEAR(path[0].joints[60].x, ends[0].joints[60].x, 1e-3);
    EXPECT_NEAR(path[3].joints[60].x, ends[1].joints[60].x, 1e-3);
    // A motion endpoint: encode the first generated motion and interpolate towards a text.
    auto motion_end = tv::LatentEndpoint::from_motion(path[1]);
    o.spherical = true;
    o.use_mean = false;
    auto mixed = model->interpolate(motion_end, b, o).motions;
    EXPECT_EQ(mixed.size(), 4u);
    auto g = model->encode_motion(path[1]);
    EXPECT_EQ(g.mu.size(), 16u);
    for (float s : g.sigma) EXPECT_GT(s, 0.0f);
}

TEST(TemosApi, InterpolateLatents) {
    std::vector<float> a{1, 0}, b{0, 2};
    auto lin = tv::interpolate_latents(a, b, {0, 0.5, 1}, false);
    EXPECT_FLOAT_EQ(lin[1][0], 0.5f);
    EXPECT_FLOAT_EQ(lin[1][1], 1.0f);
    auto sl = tv::interpolate_latents(a, b, {0, 0.5, 1}, true);
    EXPECT_NEAR(sl[0][0], 1, 1e-6);
    EXPECT_NEAR(sl[2][1], 2, 1e-6);
    EXPECT_NEAR(std::hypot(sl[1][0], sl[1][1]), 1.5, 1e-5);        // norm interpolated linearly
    EXPECT_NEAR(std::atan2(sl[1][1], sl[1][0]), M_PI / 4, 1e-5);  // direction on the great circle
    EXPECT_THROW(tv::interpolate_latents(a, {1, 2, 3}, {0.5}, false), tv::InputError);
    EXPECT_EQ(tv::interpolation_alphas(5)[1], 0.25);
    // One default duration everywhere (CLI, window, interpolation cache).
    EXPECT_EQ(tv::kTemosDefaultFrames, tv::duration_frames(tv::kTemosDefaultSeconds, false));
    EXPECT_THROW(tv::interpolation_alphas(1), tv::InputError);
    EXPECT_THROW(tv::interpolation_alphas(1001), tv::InputError);
}

TEST(TemosApi, RejectsBadInput) {
    EXPECT_EQ(tv::duration_frames(4.8, false), 60);
    EXPECT_EQ(tv::duration_frames(60, true), 60);
    EXPECT_EQ(tv::duration_frames(5000, true), 5000);
    EXPECT_THROW(tv::duration_frames(0, false), tv::InputError);
    EXPECT_THROW(tv::duration_frames(-1, true), tv::InputError);
    EXPECT_THROW(tv::duration_frames(std::nan(""), false), tv::InputError);
    EXPECT_THROW(tv::duration_frames(5001, true), tv::InputError);
    EXPECT_THROW(tv::duration_frames(401, false), tv::InputError);
    EXPECT_THROW(tv::duration_frames(2.5, true), tv::InputError);
    EXPECT_THROW(tv::duration_frames(0.01, false), tv::InputError);

    auto model = tv::Temos::load(write_tiny_bundle("tiny_bad"));
    tv::GenerateOptions o;
    o.frames = 10;
    EXPECT_THROW(model->generate("", o), tv::InputError);
    EXPECT_THROW(model->generate("   \t ", o), tv::InputError);
    EXPECT_THROW(model->generate("a person \xff walks", o), tv::InputError);
    o.samples = 0;
    EXPECT_THROW(model->generate("a person", o), tv::InputError);
    o.samples = 1001;
    EXPECT_THROW(model->generate("a person", o), tv::InputError);
    o.samples = 1;
    o.frames = 0;
    EXPECT_THROW(model->generate("a person", o), tv::InputError);
    o.frames = 5001;
    EXPECT_THROW(model->generate("a person", o), tv::InputError);
    o.frames = 10;
    o.fact = std::nan("");
    EXPECT_THROW(model->generate("a person", o), tv::InputError);
    EXPECT_THROW(model->decode({std::vector<float>(15, 0.0f)}, 10), tv::InputError);
    EXPECT_THROW(model->decode({}, 10), tv::InputError);
    std::vector<float> bad(16, 0.0f);
    bad[3] = NAN;
    EXPECT_THROW(model->decode({bad}, 10), tv::InputError);
    tv::Motion one = tv::make_motion(1, 12.5f);
    EXPECT_THROW(model->encode_motion(one), tv::InputError);
    tv::Motion wrong_fps = tv::make_motion(20, 100.0f);
    EXPECT_THROW(model->encode_motion(wrong_fps), tv::InputError);
    // Unknown words are reported.
    auto tokens = model->tokenize("a person swims");
    ASSERT_EQ(tokens.unknown_words.size(), 1u);
    EXPECT_EQ(tokens.unknown_words[0], "swims");
    EXPECT_EQ(tokens.ids.front(), 2);  // [CLS] of the tiny vocabulary
    EXPECT_EQ(tokens.ids.back(), 3);   // [SEP]
}

TEST(TemosApi, BrokenBundlesAreInputErrors) {
    const std::string dir = write_tiny_bundle("tiny_broken");
    EXPECT_THROW(tv::Temos::load(dir + "/nope"), tv::InputError);
    // A tensor missing from the weights: the error names it.
    TemosArch arch = tiny_arch();
    torch::manual_seed(1);
    tv::net::TemosNet net(arch);
    tv::SafeTensorsWriter w;
    std::vector<torch::Tensor> keep;
    for (const auto& p : net->named_parameters()) {
        if (p.key() == "motiondecoder.final_layer.bias") continue;
        auto t = p.value().detach().contiguous();
        keep.push_back(t);
        w.add_f32(p.key(), t.sizes().vec(), t.data_ptr<float>());
    }
    w.write(dir + "/weights.safetensors");
    try {
        tv::Temos::load(dir);
        FAIL() << "expected InputError";
    } catch (const tv::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("motiondecoder.final_layer.bias"), std::string::npos) << e.what();
    }
}

}  // namespace
