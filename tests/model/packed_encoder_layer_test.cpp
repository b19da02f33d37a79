// The packed few-row encoder layers (model/packed_encoder_layer.h) against the LibTorch modules
// they replace at inference: a TEMOS encoder stack (GELU and ReLU) and a DistilBERT backbone, for
// every row count up to kMaxRows; and the cases that must keep the LibTorch path.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "model/packed_encoder_layer.h"
#include "model/temos_net.h"
#include "model/temos_net_torch.h"

namespace tv {
namespace {

double max_abs_diff(const torch::Tensor& a, const torch::Tensor& b) { return (a - b).abs().max().item<double>(); }

TemosArch small_arch(const std::string& activation) {
    TemosArch a;
    a.latent_dim = 64;
    a.ff_size = 96;
    a.num_layers = 2;
    a.num_heads = 4;
    a.activation = activation;
    return a;
}

// Random norms too (torch initialises them to 1 and 0, which would hide a swapped weight/bias).
void randomise(torch::nn::Module& m) {
    torch::NoGradGuard no_grad;
    for (auto& p : m.parameters()) p.normal_(0, 0.3);
}

// Scales one weight in place. The packed copy does not see it: that tells which path ran.
void change_weight(torch::nn::Module& m, const std::string& name) {
    torch::NoGradGuard no_grad;
    m.named_parameters()[name].mul_(2);
}

TEST(PackedEncoderLayer, EncoderStackMatchesLibTorchForEveryRowCount) {
    if (!PackedEncoderLayer::usable(64, 96, 4)) GTEST_SKIP() << "skipped: this CPU has no AVX-512F";
    for (const std::string activation : {"gelu", "relu"}) {
        torch::manual_seed(11);
        net::EncoderStack stack(small_arch(activation));
        randomise(*stack);
        stack->eval();
        stack->pack_for_inference();
        ASSERT_TRUE(stack->packed());
        torch::NoGradGuard no_grad;
        for (int rows = 1; rows <= PackedEncoderLayer::kMaxRows; ++rows) {
            const auto x = torch::randn({1, rows, 64});
            const auto packed = stack->forward(x);
            torch::GradMode::set_enabled(true);  // with gradients the LibTorch path runs
            const auto reference = stack->forward(x);
            torch::GradMode::set_enabled(false);
            EXPECT_TRUE(reference.requires_grad());
            EXPECT_LT(max_abs_diff(packed, reference.detach()), 2e-5) << activation << ", " << rows << " rows";
        }
        // An all-true mask is no padding: the packed path too.
        const auto x = torch::randn({1, 7, 64});
        const auto before = stack->forward(x);
        EXPECT_EQ(max_abs_diff(stack->forward(x, torch::ones({1, 7}, torch::kBool)), before), 0.0);
        // The packed path ran: a weight changed afterwards is not seen without gradients, and is with.
        change_weight(*stack, "layers.0.linear1.weight");
        EXPECT_EQ(max_abs_diff(stack->forward(x), before), 0.0);
        torch::GradMode::set_enabled(true);
        EXPECT_GT(max_abs_diff(stack->forward(x).detach(), before), 1e-3);
        torch::GradMode::set_enabled(false);
        // Packing again picks the change up.
        stack->pack_for_inference();
        torch::GradMode::set_enabled(true);
        const auto changed = stack->forward(x).detach();
        torch::GradMode::set_enabled(false);
        EXPECT_LT(max_abs_diff(stack->forward(x), changed), 2e-5);
    }
}

TEST(PackedEncoderLayer, PaddingBatchesAndTrainingKeepTheLibTorchPath) {
    if (!PackedEncoderLayer::usable(64, 96, 4)) GTEST_SKIP() << "skipped: this CPU has no AVX-512F";
    torch::manual_seed(12);
    net::EncoderStack stack(small_arch("gelu"));
    randomise(*stack);
    stack->eval();
    torch::NoGradGuard no_grad;
    const auto x = torch::randn({1, 6, 64});
    auto valid = torch::ones({1, 6}, torch::kBool);
    valid[0][5] = false;
    const auto unpacked = stack->forward(x, valid);
    stack->pack_for_inference();
    // A padded sequence: bit-identical to the LibTorch path, so it did not take the packed one.
    EXPECT_EQ(max_abs_diff(stack->forward(x, valid), unpacked), 0.0);
    // Two sequences, and more rows than the packed layers take.
    const auto two = torch::randn({2, 6, 64});
    const auto many = torch::randn({1, PackedEncoderLayer::kMaxRows + 1, 64});
    const auto two_packed = stack->forward(two), many_packed = stack->forward(many);
    torch::GradMode::set_enabled(true);
    EXPECT_EQ(max_abs_diff(two_packed, stack->forward(two).detach()), 0.0);
    EXPECT_EQ(max_abs_diff(many_packed, stack->forward(many).detach()), 0.0);
    torch::GradMode::set_enabled(false);
    // Training mode: dropout applies, so outputs of one input differ between calls.
    stack->train();
    EXPECT_GT(max_abs_diff(stack->forward(x), stack->forward(x)), 0.0);
}

TEST(PackedEncoderLayer, DistilBertMatchesLibTorch) {
    DistilBertConfig c;
    c.vocab_size = 50;
    c.dim = 64;
    c.hidden_dim = 128;
    c.num_layers = 2;
    c.num_heads = 4;
    c.max_positions = 32;
    if (!PackedEncoderLayer::usable(c.dim, c.hidden_dim, c.num_heads)) GTEST_SKIP() << "skipped: this CPU has no AVX-512F";
    torch::manual_seed(13);
    auto bert = std::make_shared<net::DistilBertImpl>(c);
    randomise(*bert);
    torch::NoGradGuard no_grad;
    const auto ids = torch::randint(0, 50, {1, 9}, torch::kInt64);
    const auto reference = bert->forward(ids, {});
    bert->pack_for_inference();
    ASSERT_TRUE(bert->packed());
    const auto packed = bert->forward(ids, {});
    EXPECT_LT(max_abs_diff(packed, reference), 2e-5);
    // The packed path ran: a weight changed afterwards is not seen.
    change_weight(*bert, "transformer.layer.1.ffn.lin2.weight");
    EXPECT_EQ(max_abs_diff(bert->forward(ids, {}), packed), 0.0);
    bert->set_bf16(true);  // drops the packed copy
    EXPECT_FALSE(bert->packed());
    bert->pack_for_inference();  // and does not pack bf16 weights
    EXPECT_FALSE(bert->packed());
}

}  // namespace
}  // namespace tv
