#!/usr/bin/env python3
"""bench_train.py: one TEMOS training step in PyTorch eager, the reference of `temos-viz train --bench`.

The same work as tv::benchmark_train_step (model/train.cpp): a TEMOS VAE with the GloVe text head
(ReLU, Linear 100 -> D, mu/logvar tokens, sinusoidal PE, post-norm GELU encoder layers), the motion
encoder and the decoder (one memory token), both reconstruction paths with SmoothL1, the four KL
terms, the latent loss, backward and AdamW (lr 1e-4, weight decay 0.01), on a synthetic batch of
B sequences of T frames and texts of W word vectors. Modules are torch.nn's own
TransformerEncoderLayer / TransformerDecoderLayer (seq-first, as the release).

Prints one JSON line: {"seconds_per_step": ..., "threads": ..., ...}. Needs only torch
(Debian's python3-torch: run it with /usr/bin/python3).
"""
import argparse
import json
import math
import time

import torch
from torch import nn


def sinusoidal(rows, d):
    pe = torch.zeros(rows, d)
    pos = torch.arange(rows, dtype=torch.float32).unsqueeze(1)
    div = torch.exp(torch.arange(0, d, 2, dtype=torch.float32) * (-math.log(10000.0) / d))
    pe[:, 0::2] = torch.sin(pos * div)
    pe[:, 1::2] = torch.cos(pos * div)
    return pe.unsqueeze(1)  # [rows, 1, d]


class Encoder(nn.Module):
    """The release's ActorAgnosticEncoder tail on an input projection."""

    def __init__(self, nin, d, heads, ff, layers, relu_first):
        super().__init__()
        self.relu_first = relu_first
        self.proj = nn.Linear(nin, d)
        self.mu_token = nn.Parameter(torch.randn(d))
        self.logvar_token = nn.Parameter(torch.randn(d))
        layer = nn.TransformerEncoderLayer(d, heads, ff, 0.1, activation="gelu")
        self.layers = nn.TransformerEncoder(layer, layers)
        self.register_buffer("pe", sinusoidal(5000, d))

    def forward(self, x, valid):  # x [B, T, nin], valid [B, T]
        if self.relu_first:
            x = torch.relu(x)
        h = self.proj(x).permute(1, 0, 2)  # [T, B, d]
        B = h.shape[1]
        tokens = torch.stack([self.mu_token, self.logvar_token]).unsqueeze(1).expand(2, B, -1)
        h = torch.cat([tokens, h], 0)
        h = nn.functional.dropout(h + self.pe[: h.shape[0]], 0.1, self.training)
        mask = torch.cat([torch.ones(B, 2, dtype=torch.bool), valid], 1)
        out = self.layers(h, src_key_padding_mask=~mask)
        return out[0], out[1]


class Decoder(nn.Module):
    def __init__(self, d, heads, ff, layers, nfeats):
        super().__init__()
        layer = nn.TransformerDecoderLayer(d, heads, ff, 0.1, activation="gelu")
        self.layers = nn.TransformerDecoder(layer, layers)
        self.final = nn.Linear(d, nfeats)
        self.register_buffer("pe", sinusoidal(5000, d))

    def forward(self, z, valid):  # z [B, d]
        B, T = valid.shape
        q = torch.zeros(T, B, z.shape[1]) + self.pe[:T]
        q = nn.functional.dropout(q, 0.1, self.training)
        out = self.layers(q, z.unsqueeze(0), tgt_key_padding_mask=~valid)
        feats = self.final(out).permute(1, 0, 2)
        return feats * valid.unsqueeze(-1)


def kl(mu_q, lv_q, mu_p, lv_p):
    return (0.5 * (lv_p - lv_q) + (lv_q.exp() + (mu_q - mu_p) ** 2) / (2 * lv_p.exp()) - 0.5).mean()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--layers", type=int, default=6)
    ap.add_argument("--latent", type=int, default=256)
    ap.add_argument("--ff", type=int, default=1024)
    ap.add_argument("--heads", type=int, default=4)
    ap.add_argument("--batch", type=int, default=32)
    ap.add_argument("--frames", type=int, default=60)
    ap.add_argument("--words", type=int, default=12)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--warmup", type=int, default=3)
    ap.add_argument("--steps", type=int, default=10)
    a = ap.parse_args()
    torch.set_num_threads(a.threads)
    torch.manual_seed(0)
    text = Encoder(100, a.latent, a.heads, a.ff, a.layers, relu_first=True)
    motion = Encoder(64, a.latent, a.heads, a.ff, a.layers, relu_first=False)
    dec = Decoder(a.latent, a.heads, a.ff, a.layers, 64)
    params = list(text.parameters()) + list(motion.parameters()) + list(dec.parameters())
    opt = torch.optim.AdamW(params, lr=1e-4, weight_decay=0.01)
    for m in (text, motion, dec):
        m.train()
    feats = torch.randn(a.batch, a.frames, 64)
    valid = torch.ones(a.batch, a.frames, dtype=torch.bool)
    words = torch.randn(a.batch, a.words, 100)
    wvalid = torch.ones(a.batch, a.words, dtype=torch.bool)
    sl1 = nn.functional.smooth_l1_loss
    total = 0.0
    for i in range(a.warmup + a.steps):
        t0 = time.perf_counter()
        mu_t, lv_t = text(words, wvalid)
        mu_m, lv_m = motion(feats, valid)
        z_t = mu_t + (lv_t / 2).exp() * torch.randn_like(mu_t)
        z_m = mu_m + (lv_m / 2).exp() * torch.randn_like(mu_m)
        out_t, out_m = dec(z_t, valid), dec(z_m, valid)
        zeros = torch.zeros_like(mu_t)
        loss = (sl1(out_t, feats) + sl1(out_m, feats)
                + 1e-5 * (kl(mu_t, lv_t, mu_m, lv_m) + kl(mu_m, lv_m, mu_t, lv_t)
                          + kl(mu_t, lv_t, zeros, zeros) + kl(mu_m, lv_m, zeros, zeros))
                + 1e-5 * sl1(z_t, z_m))
        opt.zero_grad()
        loss.backward()
        opt.step()
        if i >= a.warmup:
            total += time.perf_counter() - t0
    print(json.dumps({"seconds_per_step": total / a.steps, "threads": a.threads, "layers": a.layers,
                      "latent": a.latent, "ff": a.ff, "heads": a.heads, "batch": a.batch, "frames": a.frames,
                      "torch": torch.__version__}))


if __name__ == "__main__":
    main()
