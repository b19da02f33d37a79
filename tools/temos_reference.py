#!/usr/bin/python3
"""temos_reference.py: an independent PyTorch reference of the TEMOS kit-mmm-xyz network.

Written from the TEMOS release's (Petrovich et al., ECCV 2022) features, network and checkpoint
names with torch.nn building blocks (nn.TransformerEncoderLayer / nn.TransformerDecoderLayer with
activation="gelu", norm_first=False, seq-first; DistilBERT as embeddings + 6 post-norm blocks of
nn.Linear / nn.LayerNorm), so that the C++ implementation (model/temos_net_torch.cpp) can be
checked against it with random weights.
Needs only Debian's python3-torch (run it with /usr/bin/python3).

Modes:
  checkpoint --out DIR [--seed S]
      A random model of the official architecture saved as a fake official release inside DIR:
        DIR/pretrained_models/kit-mmm-xyz/3l49g7hv/checkpoints/last.ckpt   (Lightning-style: state_dict
            with the official key names, `pe` buffers, position_ids, 27 `_losses.*` scalars, and
            hyper_parameters holding an object of a class that is not importable when loading)
        DIR/pretrained_models/kit-mmm-xyz/3l49g7hv/.hydra/config.yaml
        DIR/deps/transforms/joints2jfeats/rifke/kit-mmm-xyz/{mean,std}.pt  (the official statistics)
  reference --ckpt LAST.CKPT --vocab VOCAB.TXT --out REF.safetensors
      Reference outputs for fixed texts, lengths and eps (see REFERENCE CASES below).
  bench --bundle DIR --threads N [--repeats R]
      Times the same work as `temos-viz --bench` in PyTorch eager and prints one JSON object.
"""

import argparse
import json
import math
import os
import struct
import sys
import time
import types
from collections import OrderedDict

import torch
import torch.nn as nn
import torch.nn.functional as F

LATENT = 256
FF = 1024
HEADS = 4
LAYERS = 6
NFEATS = 64
DROPOUT = 0.1

MEAN = [float(v) for v in """
542.998 0.0188686 619.063 8.1684 -6.97809 725.593 -6.47698 -8.95265 764.67 1.51156 -11.1317 786.716
17.115 -109.848 755.992 -0.562777 -139.712 630.715 -74.4639 -125.09 531.954 -69.2208 91.9425 773.348
3.58589 139.964 653.665 -68.5063 136.285 555.539 -67.5928 -49.9248 542.783 0.0452402 -95.1815 322.75
33.4475 -115.431 107.724 -38.3232 -118.655 87.9429 -20.7745 -133.213 67.3446 21.8649 49.9248 543.213
-0.0452403 80.0848 320.738 27.4899 93.0993 102.374 -35.2412 97.506 83.2547 -17.5313 114.301 64.098
24.8586 0.00378303 0.21445 19.5416""".split()]
STD = [float(v) for v in """
102.275 9.44339 105.865 16.1061 32.7399 114.068 49.3273 40.4834 118.605 56.9121 45.587 121.176
60.5245 40.8233 121.492 63.0934 69.3266 130.546 93.2962 108.876 149.115 131.677 44.6455 123.654
62.2908 67.0839 134.738 94.8275 103.858 151.421 133.45 5.10788 103.111 12.4313 44.3511 101.627
63.0578 73.7922 111.286 98.4372 77.761 112.225 104.467 83.6864 112.621 115.191 5.10788 101.736
12.4313 44.5315 100.381 63.0124 70.6874 112.136 97.8177 75.0973 113.155 104.016 81.7882 113.663
114.804 0.600295 20.6023 35.8974""".split()]
assert len(MEAN) == 64 and len(STD) == 64


# ---- the network ------------------------------------------------------------------------------

class PositionalEncoding(nn.Module):
    """Interleaved sinusoidal table [5000, 1, d], added to seq-first input, then dropout."""

    def __init__(self, d, max_len=5000):
        super().__init__()
        self.dropout = nn.Dropout(DROPOUT)
        pe = torch.zeros(max_len, d)
        position = torch.arange(0, max_len, dtype=torch.float).unsqueeze(1)
        div_term = torch.exp(torch.arange(0, d, 2).float() * (-math.log(10000.0) / d))
        pe[:, 0::2] = torch.sin(position * div_term)
        pe[:, 1::2] = torch.cos(position * div_term)
        self.register_buffer("pe", pe.unsqueeze(0).transpose(0, 1))

    def forward(self, x):
        return self.dropout(x + self.pe[: x.shape[0], :])


class DistilBertAttention(nn.Module):
    def __init__(self, dim, heads):
        super().__init__()
        self.heads = heads
        self.q_lin = nn.Linear(dim, dim)
        self.k_lin = nn.Linear(dim, dim)
        self.v_lin = nn.Linear(dim, dim)
        self.out_lin = nn.Linear(dim, dim)

    def forward(self, x, mask):
        bs, L, dim = x.shape
        hd = dim // self.heads

        def shape(t):
            return t.view(bs, L, self.heads, hd).transpose(1, 2)

        q = shape(self.q_lin(x)) / math.sqrt(hd)
        k = shape(self.k_lin(x))
        v = shape(self.v_lin(x))
        scores = torch.matmul(q, k.transpose(2, 3))
        scores = scores.masked_fill((mask == 0).view(bs, 1, 1, L), torch.finfo(scores.dtype).min)
        ctx = torch.matmul(F.softmax(scores, dim=-1), v)
        return self.out_lin(ctx.transpose(1, 2).reshape(bs, L, dim))


class DistilBertFFN(nn.Module):
    def __init__(self, dim, hidden):
        super().__init__()
        self.lin1 = nn.Linear(dim, hidden)
        self.lin2 = nn.Linear(hidden, dim)

    def forward(self, x):
        return self.lin2(F.gelu(self.lin1(x)))


class DistilBertBlock(nn.Module):
    def __init__(self, dim=768, heads=12, hidden=3072):
        super().__init__()
        self.attention = DistilBertAttention(dim, heads)
        self.sa_layer_norm = nn.LayerNorm(dim, eps=1e-12)
        self.ffn = DistilBertFFN(dim, hidden)
        self.output_layer_norm = nn.LayerNorm(dim, eps=1e-12)

    def forward(self, x, mask):
        x = self.sa_layer_norm(self.attention(x, mask) + x)
        return self.output_layer_norm(self.ffn(x) + x)


class DistilBertEmbeddings(nn.Module):
    def __init__(self, vocab=30522, dim=768, max_pos=512):
        super().__init__()
        self.word_embeddings = nn.Embedding(vocab, dim)
        self.position_embeddings = nn.Embedding(max_pos, dim)
        self.LayerNorm = nn.LayerNorm(dim, eps=1e-12)
        self.register_buffer("position_ids", torch.arange(max_pos).expand((1, -1)))

    def forward(self, ids):
        pos = self.position_ids[:, : ids.shape[1]]
        return self.LayerNorm(self.word_embeddings(ids) + self.position_embeddings(pos))


class DistilBertTransformer(nn.Module):
    def __init__(self):
        super().__init__()
        self.layer = nn.ModuleList([DistilBertBlock() for _ in range(6)])

    def forward(self, x, mask):
        for block in self.layer:
            x = block(x, mask)
        return x


class DistilBert(nn.Module):
    def __init__(self):
        super().__init__()
        self.embeddings = DistilBertEmbeddings()
        self.transformer = DistilBertTransformer()

    def forward(self, ids, mask):
        return self.transformer(self.embeddings(ids), mask)


def encoder_stack():
    layer = nn.TransformerEncoderLayer(d_model=LATENT, nhead=HEADS, dim_feedforward=FF, dropout=DROPOUT,
                                       activation="gelu", norm_first=False)
    return nn.TransformerEncoder(layer, num_layers=LAYERS)


def encode_with_distribution_tokens(enc, x, mask):
    """The encoder pass the text and motion encoders share: mu and logvar tokens in front of the
    embedded sequence x (batch-first, [B, T, LATENT]), positional encoding, the transformer with the
    padding masked; returns (mu, logvar). `enc` holds mu_token, logvar_token, sequence_pos_encoding
    and seqTransEncoder (the official attribute names, hence the checkpoint's key names)."""
    bs = x.shape[0]
    x = x.permute(1, 0, 2)
    mu_token = torch.tile(enc.mu_token, (bs,)).reshape(bs, -1)
    logvar_token = torch.tile(enc.logvar_token, (bs,)).reshape(bs, -1)
    xseq = torch.cat((mu_token[None], logvar_token[None], x), 0)
    aug_mask = torch.cat((torch.ones((bs, 2), dtype=torch.bool), mask), 1)
    xseq = enc.sequence_pos_encoding(xseq)
    final = enc.seqTransEncoder(xseq, src_key_padding_mask=~aug_mask)
    return final[0], final[1]


class TextEncoder(nn.Module):
    """DistilbertActorAgnosticEncoder: ReLU then Linear 768 -> 256, mu/logvar tokens, PE, 6 layers."""

    def __init__(self):
        super().__init__()
        self.text_model = DistilBert()
        self.projection = nn.Sequential(nn.ReLU(), nn.Linear(768, LATENT))
        self.mu_token = nn.Parameter(torch.randn(LATENT))
        self.logvar_token = nn.Parameter(torch.randn(LATENT))
        self.sequence_pos_encoding = PositionalEncoding(LATENT)
        self.seqTransEncoder = encoder_stack()

    def forward(self, ids, mask):
        return encode_with_distribution_tokens(self, self.projection(self.text_model(ids, mask)), mask)


class MotionEncoder(nn.Module):
    def __init__(self):
        super().__init__()
        self.skel_embedding = nn.Linear(NFEATS, LATENT)
        self.mu_token = nn.Parameter(torch.randn(LATENT))
        self.logvar_token = nn.Parameter(torch.randn(LATENT))
        self.sequence_pos_encoding = PositionalEncoding(LATENT)
        self.seqTransEncoder = encoder_stack()

    def forward(self, features, mask):
        return encode_with_distribution_tokens(self, self.skel_embedding(features), mask)


class MotionDecoder(nn.Module):
    def __init__(self):
        super().__init__()
        self.sequence_pos_encoding = PositionalEncoding(LATENT)
        layer = nn.TransformerDecoderLayer(d_model=LATENT, nhead=HEADS, dim_feedforward=FF, dropout=DROPOUT,
                                           activation="gelu", norm_first=False)
        self.seqTransDecoder = nn.TransformerDecoder(layer, num_layers=LAYERS)
        self.final_layer = nn.Linear(LATENT, NFEATS)

    def forward(self, z, lengths):
        mask = lengths_to_mask(lengths)
        bs, nframes = mask.shape
        z = z[None]  # one memory token
        time_queries = torch.zeros(nframes, bs, LATENT)
        time_queries = self.sequence_pos_encoding(time_queries)
        output = self.seqTransDecoder(tgt=time_queries, memory=z, tgt_key_padding_mask=~mask)
        output = self.final_layer(output)
        output[~mask.T] = 0
        return output.permute(1, 0, 2)


class Temos(nn.Module):
    def __init__(self):
        super().__init__()
        self.textencoder = TextEncoder()
        self.motionencoder = MotionEncoder()
        self.motiondecoder = MotionDecoder()


def lengths_to_mask(lengths):
    lengths = torch.as_tensor(lengths)
    return torch.arange(int(lengths.max()))[None, :] < lengths[:, None]


def randomise(model, seed):
    """Random weights of trained-model scale: default init, plus non-trivial norms and biases so
    that a swapped weight/bias or a missing bias shows up in the parity test."""
    torch.manual_seed(seed)
    for m in model.modules():
        if hasattr(m, "reset_parameters") and not isinstance(m, (nn.TransformerEncoder, nn.TransformerDecoder)):
            m.reset_parameters()
    with torch.no_grad():
        for name, p in model.named_parameters():
            if "LayerNorm" in name or "layer_norm" in name or ".norm" in name:
                p.copy_((1.0 + 0.1 * torch.randn_like(p)) if name.endswith("weight") else 0.1 * torch.randn_like(p))
            elif name.endswith("in_proj_bias") or name.endswith("out_proj.bias"):
                p.copy_(0.02 * torch.randn_like(p))
            elif "word_embeddings" in name or "position_embeddings" in name:
                p.copy_(0.02 * torch.randn_like(p))
    model.eval()


# ---- a small WordPiece for the reference texts (ASCII only) -----------------------------------

def load_vocab(path):
    with open(path, encoding="utf-8") as f:
        return {line.rstrip("\n"): i for i, line in enumerate(f)}


def wordpiece_ids(text, vocab):
    """BERT uncased for plain ASCII text: lower-case, split on whitespace and punctuation, greedy
    longest-match-first WordPiece with ## continuations."""
    words, cur = [], ""
    for ch in text.lower():
        if ch.isspace():
            if cur:
                words.append(cur)
            cur = ""
        elif (33 <= ord(ch) <= 47) or (58 <= ord(ch) <= 64) or (91 <= ord(ch) <= 96) or (123 <= ord(ch) <= 126):
            if cur:
                words.append(cur)
            words.append(ch)
            cur = ""
        else:
            cur += ch
    if cur:
        words.append(cur)
    ids = [vocab["[CLS]"]]
    for w in words:
        start, pieces = 0, []
        while start < len(w):
            end, found = len(w), None
            while start < end:
                piece = ("##" if start > 0 else "") + w[start:end]
                if piece in vocab:
                    found = piece
                    break
                end -= 1
            if found is None:
                pieces = ["[UNK]"]
                break
            pieces.append(found)
            start = end
        ids.extend(vocab[p] for p in pieces)
    ids.append(vocab["[SEP]"])
    return ids


# ---- checkpoint ---------------------------------------------------------------------------------

def fake_hparams_object():
    """An object whose class lives in a module that does not exist at load time (like the
    OmegaConf DictConfig of a real Lightning checkpoint)."""
    mod = types.ModuleType("omegaconf_standin_for_tests.dictconfig")
    sys.modules["omegaconf_standin_for_tests"] = types.ModuleType("omegaconf_standin_for_tests")
    sys.modules["omegaconf_standin_for_tests.dictconfig"] = mod

    class DictConfig:
        def __init__(self, content):
            self._content = content

    DictConfig.__module__ = "omegaconf_standin_for_tests.dictconfig"
    DictConfig.__qualname__ = "DictConfig"
    mod.DictConfig = DictConfig
    return DictConfig({"modelname": "temos", "latent_dim": 256, "ff_size": 1024, "num_layers": 6,
                       "num_head": 6, "dropout": 0.1, "activation": "gelu",
                       "textencoder": DictConfig({"modelpath": "distilbert-base-uncased", "finetune": False})})


def make_checkpoint(args):
    model = Temos()
    randomise(model, args.seed)
    state = OrderedDict(model.state_dict())
    losses = ["recons_text2jfeats", "recons_jfeats2jfeats", "kl_text2motion", "kl_motion2text", "kl_text",
              "kl_motion", "latent_manifold", "total", "count"]
    for split in ("train", "val", "test"):
        for name in losses:
            state[f"_losses.losses_{split}.{name}"] = torch.tensor(0.0)
    run = os.path.join(args.out, "pretrained_models", "kit-mmm-xyz", "3l49g7hv")
    os.makedirs(os.path.join(run, "checkpoints"), exist_ok=True)
    os.makedirs(os.path.join(run, ".hydra"), exist_ok=True)
    ckpt = {"epoch": 999, "global_step": 123456, "pytorch-lightning_version": "1.3.8", "state_dict": state,
            "hyper_parameters": fake_hparams_object(), "callbacks": {}, "optimizer_states": [], "lr_schedulers": []}
    torch.save(ckpt, os.path.join(run, "checkpoints", "last.ckpt"))
    with open(os.path.join(run, ".hydra", "config.yaml"), "w") as f:
        f.write("# random weights written by tools/temos_reference.py (tests)\n"
                "model:\n  modelname: temos\n  latent_dim: 256\n  ff_size: 1024\n  num_layers: 6\n"
                "  num_head: 6\n  dropout: 0.1\n  activation: gelu\n"
                "data:\n  dataname: kit-mmm-xyz\n  framerate: 12.5\n")
    stats = os.path.join(args.out, "deps", "transforms", "joints2jfeats", "rifke", "kit-mmm-xyz")
    os.makedirs(stats, exist_ok=True)
    torch.save(torch.tensor(MEAN, dtype=torch.float32), os.path.join(stats, "jfeats_mean.pt"))
    torch.save(torch.tensor(STD, dtype=torch.float32), os.path.join(stats, "jfeats_std.pt"))
    print(run)


def load_model_from_state(state):
    model = Temos()
    own = model.state_dict()
    missing = [k for k in own if k not in state]
    if missing:
        raise SystemExit(f"checkpoint lacks {len(missing)} tensors, e.g. {missing[:3]}")
    model.load_state_dict({k: state[k] for k in own})
    model.eval()
    return model


def load_checkpoint_state(path):
    # This script defines the stand-in hyper-parameter class itself, so it can simply install it
    # again before unpickling (the converter under test must cope without it).
    fake_hparams_object()
    return torch.load(path, map_location="cpu")["state_dict"]


# ---- safetensors (tiny writer/reader for the reference file and bundles) ------------------------

def save_safetensors(path, tensors):
    header, blobs, offset = {}, [], 0
    dtypes = {torch.float32: "F32", torch.int64: "I64", torch.float64: "F64"}
    for name, t in tensors.items():
        t = t.detach().contiguous().cpu()
        raw = t.numpy().tobytes()
        header[name] = {"dtype": dtypes[t.dtype], "shape": list(t.shape), "data_offsets": [offset, offset + len(raw)]}
        blobs.append(raw)
        offset += len(raw)
    h = json.dumps(header).encode()
    h += b" " * ((8 - len(h) % 8) % 8)
    with open(path + ".tmp", "wb") as f:
        f.write(struct.pack("<Q", len(h)))
        f.write(h)
        for b in blobs:
            f.write(b)
    os.replace(path + ".tmp", path)


def load_safetensors(path):
    import numpy as np
    with open(path, "rb") as f:
        data = f.read()
    n = struct.unpack("<Q", data[:8])[0]
    header = json.loads(data[8:8 + n])
    base = 8 + n
    kinds = {"F32": np.float32, "F16": np.float16, "BF16": None, "I64": np.int64, "F64": np.float64}
    out = {}
    for name, info in header.items():
        if name == "__metadata__":
            continue
        a, b = info["data_offsets"]
        if info["dtype"] == "BF16":
            raw = np.frombuffer(data[base + a:base + b], dtype=np.uint16).astype(np.uint32) << 16
            arr = raw.view(np.float32)
        else:
            arr = np.frombuffer(data[base + a:base + b], dtype=kinds[info["dtype"]])
        out[name] = torch.from_numpy(arr.copy()).reshape(info["shape"]).float() if info["dtype"] != "I64" else \
            torch.from_numpy(arr.copy()).reshape(info["shape"])
    return out


# ---- reference cases ---------------------------------------------------------------------------
# Texts (each also encoded in one padded batch), eps from manual_seed(0) then randn([3, 256]),
# decoded at one length (60) and at per-sample lengths (60, 37, 100); the motion encoder on random
# normalised features of lengths 80 and 45 (one padded batch).

REF_TEXTS = ["a person walks forward.", "someone jumps twice, then sits down", "A man kicks with his left leg!"]
REF_SEED = 0
REF_SAMPLES = 3
REF_FRAMES = 60
REF_LENGTHS = [60, 37, 100]
REF_MOTION_LENGTHS = [80, 45]


@torch.no_grad()
def make_reference(args):
    model = load_model_from_state(load_checkpoint_state(args.ckpt))
    vocab = load_vocab(args.vocab)
    out = {}
    ids_list = [wordpiece_ids(t, vocab) for t in REF_TEXTS]
    L = max(len(i) for i in ids_list)
    ids = torch.zeros(len(ids_list), L, dtype=torch.int64)
    mask = torch.zeros(len(ids_list), L, dtype=torch.bool)
    for b, seq in enumerate(ids_list):
        out[f"text{b}.ids"] = torch.tensor(seq, dtype=torch.int64)
        single = torch.tensor([seq])
        mu, logvar = model.textencoder(single, torch.ones_like(single, dtype=torch.bool))
        out[f"text{b}.mu"] = mu[0]
        out[f"text{b}.logvar"] = logvar[0]
        ids[b, :len(seq)] = single[0]
        mask[b, :len(seq)] = True
    mu_b, logvar_b = model.textencoder(ids, mask)
    out["batch.mu"] = mu_b
    out["batch.logvar"] = logvar_b

    mu, logvar = out["text0.mu"], out["text0.logvar"]
    torch.manual_seed(REF_SEED)
    eps = torch.randn(REF_SAMPLES, LATENT)
    z = mu[None] + torch.exp(logvar / 2)[None] * eps
    out["eps"] = eps
    out["z"] = z
    out["decoded_same"] = model.motiondecoder(z, torch.tensor([REF_FRAMES] * REF_SAMPLES))
    out["decoded_lengths"] = model.motiondecoder(z, torch.tensor(REF_LENGTHS))
    out["decoded_lengths.lengths"] = torch.tensor(REF_LENGTHS, dtype=torch.int64)

    g = torch.Generator().manual_seed(7)
    T = max(REF_MOTION_LENGTHS)
    feats = torch.randn(len(REF_MOTION_LENGTHS), T, NFEATS, generator=g)
    mmask = lengths_to_mask(REF_MOTION_LENGTHS)
    feats[~mmask] = 0
    mmu, mlogvar = model.motionencoder(feats, mmask)
    out["motion.features"] = feats
    out["motion.lengths"] = torch.tensor(REF_MOTION_LENGTHS, dtype=torch.int64)
    out["motion.mu"] = mmu
    out["motion.logvar"] = mlogvar
    save_safetensors(args.out, out)
    print(f"wrote {args.out}: {len(out)} tensors")


# ---- bench: the same work as temos-viz --bench, in PyTorch eager ----------------------------------

def rifke_inverse(feats, mean, std):
    """Normalised features [T, 64] -> joints [T, 21, 3] (the release's rifke inverse)."""
    f = feats * std + mean
    T = f.shape[0]
    root_y = f[:, 0]
    poses = f[:, 1:61].reshape(T, 20, 3).clone()
    dtheta = f[:, 61]
    vel = f[:, 62:64]
    theta = torch.cumsum(dtheta, 0)
    theta = theta - theta[0]
    c, s = torch.cos(theta), torch.sin(theta)
    x, z = poses[..., 0], poses[..., 2]
    poses[..., 0] = x * c[:, None] + z * s[:, None]
    poses[..., 2] = -x * s[:, None] + z * c[:, None]
    vx = vel[:, 0] * c + vel[:, 1] * s
    vz = -vel[:, 0] * s + vel[:, 1] * c
    tx = torch.cumsum(vx, 0)
    tz = torch.cumsum(vz, 0)
    tx, tz = tx - tx[0], tz - tz[0]
    poses[..., 0] += tx[:, None]
    poses[..., 2] += tz[:, None]
    root = torch.stack((tx, root_y, tz), -1)[:, None]
    return torch.cat((root, poses), 1)


def bundle_model(bundle):
    with open(os.path.join(bundle, "config.json")) as f:
        cfg = json.load(f)
    queries = cfg.get("architecture", {}).get("decoder_queries", "positional")
    if queries != "positional":
        raise SystemExit(f"{bundle}: decoder_queries '{queries}' is not the release's decoder, which this reference implements")
    state = load_safetensors(os.path.join(bundle, cfg.get("weights_file", "weights.safetensors")))
    model = Temos()
    own = model.state_dict()
    for k in own:
        if k not in state:
            state[k] = own[k]  # pe / position_ids: constants the bundle does not carry
    model.load_state_dict({k: state[k] for k in own})
    model.eval()
    norm = cfg.get("normalization", cfg.get("features", {}))
    mean = torch.tensor(norm.get("mean", MEAN), dtype=torch.float32)
    std = torch.tensor(norm.get("std", STD), dtype=torch.float32)
    return model, mean, std


def stats_ms(times, cpu_times=None):
    out = _stats(times)
    if cpu_times:
        out["cpu_median_ms"] = _stats(cpu_times)["median_ms"]
    return out


def _stats(times):
    times = sorted(times)
    med = times[len(times) // 2] if len(times) % 2 else 0.5 * (times[len(times) // 2 - 1] + times[len(times) // 2])
    p95 = times[min(len(times) - 1, int(math.ceil(0.95 * len(times))) - 1)]
    return {"median_ms": 1e3 * med, "p95_ms": 1e3 * p95}


@torch.no_grad()
def bench(args):
    torch.set_num_threads(args.threads)
    t0 = time.perf_counter()
    model, mean, std = bundle_model(args.bundle)
    vocab = load_vocab(os.path.join(args.bundle, "vocab.txt"))
    load_s = time.perf_counter() - t0
    text_a, text_b = "a person walks forward", "a person jumps up and down"

    def text_to_joints(text, n, frames):
        ids = torch.tensor([wordpiece_ids(text, vocab)])
        mu, logvar = model.textencoder(ids, torch.ones_like(ids, dtype=torch.bool))
        torch.manual_seed(0)
        z = mu + torch.exp(logvar / 2) * torch.randn(n, LATENT)
        feats = model.motiondecoder(z, torch.tensor([frames] * n))
        return [rifke_inverse(feats[i], mean, std) for i in range(n)]

    def interpolation(k, frames):
        ia = torch.tensor([wordpiece_ids(text_a, vocab)])
        ib = torch.tensor([wordpiece_ids(text_b, vocab)])
        za = model.textencoder(ia, torch.ones_like(ia, dtype=torch.bool))[0]
        zb = model.textencoder(ib, torch.ones_like(ib, dtype=torch.bool))[0]
        alphas = torch.linspace(0, 1, k)[:, None]
        z = (1 - alphas) * za + alphas * zb
        feats = model.motiondecoder(z, torch.tensor([frames] * k))
        return [rifke_inverse(feats[i], mean, std) for i in range(k)]

    cases = {
        "text_1x60": lambda: text_to_joints(text_a, 1, 60),
        "text_10x60": lambda: text_to_joints(text_a, 10, 60),
        "text_1x200": lambda: text_to_joints(text_a, 1, 200),
        "text_10x200": lambda: text_to_joints(text_a, 10, 200),
        "interp_10x60": lambda: interpolation(10, 60),
    }
    result = {"threads": args.threads, "load_s": load_s, "torch": torch.__version__}
    for name, fn in cases.items():
        for _ in range(2):
            fn()
        times, cpu = [], []
        for _ in range(args.repeats):
            t, c = time.perf_counter(), time.process_time()
            fn()
            times.append(time.perf_counter() - t)
            cpu.append(time.process_time() - c)
        result[name] = stats_ms(times, cpu)
    print(json.dumps(result))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="mode", required=True)
    c = sub.add_parser("checkpoint")
    c.add_argument("--out", required=True)
    c.add_argument("--seed", type=int, default=1234)
    r = sub.add_parser("reference")
    r.add_argument("--ckpt", required=True)
    r.add_argument("--vocab", required=True)
    r.add_argument("--out", required=True)
    b = sub.add_parser("bench")
    b.add_argument("--bundle", required=True)
    b.add_argument("--threads", type=int, default=1)
    b.add_argument("--repeats", type=int, default=20)
    args = ap.parse_args()
    torch.set_num_threads(getattr(args, "threads", 1) or 1)
    {"checkpoint": make_checkpoint, "reference": make_reference, "bench": bench}[args.mode](args)


if __name__ == "__main__":
    main()
