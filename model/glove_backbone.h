// glove_backbone.h: the "glove" text backbone as a LibTorch module (torch-internal header).
//
// Included only by model/*.cpp that already include <torch/torch.h> (the network loader, training).
// The backbone maps token ids (rows of the bundle's GloVe table, model/glove.h) to their frozen
// 100-d vectors: ids [B, L] -> [B, L, 100], padded positions zero. The table is NOT a parameter or
// buffer: it lives in the bundle's glove_vectors.safetensors, not in weights.safetensors, so the
// weights of a glove bundle are exactly the trainable TEMOS tensors. After the network is built,
// set_glove_table() fills it.
#pragma once

#include <torch/torch.h>

#include "model/glove.h"
#include "model/temos_net_torch.h"

namespace tv::net {

class GloveBackboneImpl : public TextBackboneImpl {
public:
    explicit GloveBackboneImpl(int64_t width) : width_(width) {}
    torch::Tensor forward(const torch::Tensor& ids, const torch::Tensor& valid) override;
    int64_t width() const override { return width_; }

    // [V, width] float32. Throws InputError when the width differs from the architecture's.
    void set_table(torch::Tensor table);
    const torch::Tensor& table() const { return table_; }

private:
    int64_t width_;
    torch::Tensor table_;
};

// Registers the kind "glove" with register_text_backbone_kind (idempotent, thread-safe). Called by
// the loader and by training before building a TemosNet whose text_kind is "glove".
void register_glove_backbone();

// Copies a GloVe table into the backbone of a network of kind "glove" (dynamic_cast on
// textencoder->text_model; throws InputError when the network is of another kind).
void set_glove_table(TextBackboneImpl& backbone, const GloveTable& table);

// The table as a [V, 100] float32 tensor.
torch::Tensor glove_table_tensor(const GloveTable& table);

}  // namespace tv::net
