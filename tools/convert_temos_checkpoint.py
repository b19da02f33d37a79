#!/usr/bin/python3
"""convert_temos_checkpoint.py: turn the official TEMOS release into a temos-viz model bundle.

Needs only PyTorch (Debian's python3-torch; run with /usr/bin/python3). No Lightning, Hydra or
OmegaConf: the checkpoint's pickle is read with inert stand-in classes for everything that is not a
tensor or a plain container (so a checkpoint also cannot run code while it is read).

Where the inputs come from (the official release, github.com/Mathux/TEMOS):
  RUN    pretrained_models/kit-mmm-xyz/3l49g7hv   from the release's
         prepare/download_pretrained_models.sh (pretrained_models.tgz, md5
         201c4344ac70bce60035fdf46dc8c247); holds checkpoints/last.ckpt
         and .hydra/config.yaml. Only the kit-mmm-xyz run (MMM skeleton, rifke features) fits.
  STATS  deps/transforms/joints2jfeats/rifke/kit-mmm-xyz   in the release's repository
         (jfeats_mean.pt, jfeats_std.pt: the feature statistics, which are not inside the checkpoint).
  VOCAB  vocab.txt of distilbert-base-uncased (30522 lines, md5 64800d5d8528ce344256daf115d4965e).

The one command:
  /usr/bin/python3 tools/convert_temos_checkpoint.py \\
      --run TEMOS/pretrained_models/kit-mmm-xyz/3l49g7hv \\
      --stats TEMOS/deps/transforms/joints2jfeats/rifke/kit-mmm-xyz \\
      --vocab distilbert-base-uncased/vocab.txt --out models/temos-kit-mmm-xyz

Output: a bundle directory (model/bundle.h) with config.json, weights.safetensors, vocab.txt.
Every parameter keeps its official state_dict name. Dropped: the 27 `_losses.*` loss accumulators,
DistilBERT's `position_ids` (the constant 0..511) and the three `sequence_pos_encoding.pe` buffers
(the sinusoidal table, recomputed by temos-viz; the converter first checks that the checkpoint's
tables are exactly that sinusoid, so nothing is lost).

Exit status: 0 on success, 2 for bad input (a clear one-line message names the file and what is
wrong), 1 for an internal failure.
"""

import argparse
import hashlib
import io
import json
import math
import os
import pickle
import re
import shutil
import sys
import tempfile
import zipfile
from collections import OrderedDict

import torch

FORMAT_VERSION = 1
OFFICIAL_VOCAB_MD5 = "64800d5d8528ce344256daf115d4965e"
NFEATS = 64
FPS = 12.5


class InputError(Exception):
    """The user's input is wrong: printed on one line, exit status 2."""


# ---- unpickling without Lightning / OmegaConf -------------------------------------------------
#
# torch.load cannot be used: it imports every class the pickle names (Lightning, OmegaConf), and
# Debian's torch 1.13 ignores its pickle_module argument. A torch file (since torch 1.6) is a zip
# archive: `<prefix>/data.pkl` (the pickled object tree) and `<prefix>/data/<key>` (the raw bytes of
# each storage, little-endian). We unpickle data.pkl ourselves: tensors are rebuilt from the
# storages, plain containers are real, and every other class becomes an inert stand-in.

# Globals a checkpoint may name that are real and harmless (containers, codecs).
_ALLOWED = {
    ("collections", "OrderedDict"), ("collections", "defaultdict"),
    ("builtins", "set"), ("builtins", "frozenset"), ("builtins", "slice"), ("builtins", "complex"),
    ("builtins", "bytearray"), ("builtins", "list"), ("builtins", "dict"), ("builtins", "tuple"),
    ("builtins", "int"), ("builtins", "float"), ("builtins", "str"), ("builtins", "bool"),
    ("_codecs", "encode"), ("copyreg", "_reconstructor"),
}

# Typed storage class names of the persistent ids -> element type.
_STORAGE_DTYPES = {
    "FloatStorage": torch.float32, "DoubleStorage": torch.float64, "HalfStorage": torch.float16,
    "BFloat16Storage": torch.bfloat16, "LongStorage": torch.int64, "IntStorage": torch.int32,
    "ShortStorage": torch.int16, "CharStorage": torch.int8, "ByteStorage": torch.uint8,
    "BoolStorage": torch.bool,
}


class StandIn(dict):
    """Stand-in for a class the checkpoint names but we do not import (Lightning's AttributeDict,
    OmegaConf's DictConfig, numpy scalars in hyper-parameters...). Keeps whatever it is given and
    does nothing. It is a dict with append/extend so that the pickle opcodes that fill dict and
    list subclasses (SETITEMS, APPENDS) work on it."""

    def __init__(self, *args, **kwargs):
        super().__init__()
        self._args = args
        self._kwargs = kwargs

    def __setstate__(self, state):
        self._state = state

    def append(self, item):  # NEWOBJ skips __init__: create the list on first use
        self.__dict__.setdefault("_items", []).append(item)

    def extend(self, items):
        self.__dict__.setdefault("_items", []).extend(items)

    def __repr__(self):
        return f"<stand-in {type(self).__module__}.{type(self).__qualname__}>"


class _StorageType:
    def __init__(self, dtype):
        self.dtype = dtype


def _rebuild_tensor(storage, offset, size, stride, *unused):
    # storage: the flat tensor of one storage (see persistent_load)
    if storage.numel() == 0:
        return torch.empty(size, dtype=storage.dtype)
    return torch.as_strided(storage, tuple(size), tuple(stride), offset)


def _rebuild_parameter(data, requires_grad=False, backward_hooks=None, *unused):
    return data


class CheckpointUnpickler(pickle.Unpickler):
    def __init__(self, file, archive, prefix, path):
        super().__init__(file, encoding="utf-8")
        self.archive, self.prefix, self.path = archive, prefix, path
        self.storages = {}
        self.replaced = set()

    def find_class(self, module, name):
        if (module, name) in _ALLOWED:
            return super().find_class(module, name)
        if module in ("torch._utils", "torch._tensor") and name in (
                "_rebuild_tensor", "_rebuild_tensor_v2"):
            return _rebuild_tensor
        if module == "torch._utils" and name in ("_rebuild_parameter", "_rebuild_parameter_with_state"):
            return _rebuild_parameter
        if module in ("torch._utils", "torch._tensor") and name == "_rebuild_from_type_v2":
            return lambda func, new_type, args, state: func(*args)  # tensor subclasses: plain
        if module in ("torch", "torch.storage") and name in _STORAGE_DTYPES:
            return _StorageType(_STORAGE_DTYPES[name])
        if module == "torch" and isinstance(getattr(torch, name, None), torch.dtype):
            return getattr(torch, name)
        if module == "torch" and name in ("Size", "device"):
            return getattr(torch, name)
        self.replaced.add(f"{module}.{name}")
        return type(name, (StandIn,), {"__module__": module, "__qualname__": name})

    def persistent_load(self, saved_id):
        if not (isinstance(saved_id, tuple) and saved_id and saved_id[0] == "storage"):
            raise InputError(f"{self.path}: unsupported persistent id {saved_id!r:.80}")
        _, storage_type, key, _location, numel = saved_id[:5]
        dtype = storage_type.dtype if isinstance(storage_type, _StorageType) else None
        if dtype is None:
            raise InputError(f"{self.path}: storage '{key}' has an unknown type {storage_type!r:.60}")
        if key not in self.storages:
            try:
                raw = self.archive.read(f"{self.prefix}data/{key}")
            except KeyError:
                raise InputError(f"{self.path}: storage '{key}' is missing from the archive (truncated?)")
            itemsize = torch.empty(0, dtype=dtype).element_size()
            if len(raw) != numel * itemsize:
                raise InputError(f"{self.path}: storage '{key}' has {len(raw)} bytes, expected "
                                 f"{numel * itemsize}")
            flat = (torch.frombuffer(bytearray(raw), dtype=dtype) if raw
                    else torch.empty(0, dtype=dtype))
            self.storages[key] = flat
        return self.storages[key]


def load_torch_file(path, what):
    """Loads a torch.save() zip file without importing the classes it names. Returns
    (object, names of the classes replaced by stand-ins)."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: missing ({what})")
    if not zipfile.is_zipfile(path):
        raise InputError(f"{path}: not a torch zip archive ({what}; files saved by torch < 1.6 are "
                         "not supported: re-save them with torch.save in a newer torch)")
    try:
        with zipfile.ZipFile(path) as archive:
            pickles = [n for n in archive.namelist() if n.endswith("data.pkl")]
            if len(pickles) != 1:
                raise InputError(f"{path}: expected one data.pkl in the archive, found {len(pickles)}")
            prefix = pickles[0][: -len("data.pkl")]
            unpickler = CheckpointUnpickler(io.BytesIO(archive.read(pickles[0])), archive, prefix, path)
            obj = unpickler.load()
            return obj, unpickler.replaced
    except InputError:
        raise
    except (zipfile.BadZipFile, pickle.UnpicklingError, EOFError, ValueError, TypeError,
            AttributeError, IndexError, KeyError, RuntimeError, OSError) as e:
        raise InputError(f"{path}: cannot be read ({what}): {type(e).__name__}: {e}")


# ---- checks -----------------------------------------------------------------------------------

def sinusoid(rows, d):
    """The interleaved positional table of the release's `pe` buffers: [rows, 1, d]."""
    pe = torch.zeros(rows, d)
    position = torch.arange(0, rows, dtype=torch.float).unsqueeze(1)
    div = torch.exp(torch.arange(0, d, 2).float() * (-math.log(10000.0) / d))
    pe[:, 0::2] = torch.sin(position * div)
    pe[:, 1::2] = torch.cos(position * div)
    return pe.unsqueeze(1)


def need(state, name, ckpt_path, ndim=None):
    if name not in state:
        raise InputError(f"{ckpt_path}: tensor '{name}' missing: not a TEMOS kit-mmm-xyz checkpoint")
    t = state[name]
    if ndim is not None and t.dim() != ndim:
        raise InputError(f"{ckpt_path}: tensor '{name}' has shape {list(t.shape)}, expected {ndim} dims")
    return t


def count_layers(state, prefix):
    n = 0
    pattern = re.compile(re.escape(prefix) + r"(\d+)\.")
    for k in state:
        m = pattern.match(k)
        if m:
            n = max(n, int(m.group(1)) + 1)
    return n


def infer_architecture(state, ckpt_path):
    latent = need(state, "textencoder.mu_token", ckpt_path, 1).shape[0]
    ff = need(state, "textencoder.seqTransEncoder.layers.0.linear1.weight", ckpt_path, 2).shape[0]
    nfeats = need(state, "motiondecoder.final_layer.weight", ckpt_path, 2).shape[0]
    layers = count_layers(state, "textencoder.seqTransEncoder.layers.")
    for prefix in ("motionencoder.seqTransEncoder.layers.", "motiondecoder.seqTransDecoder.layers."):
        if count_layers(state, prefix) != layers:
            raise InputError(f"{ckpt_path}: {prefix}* has {count_layers(state, prefix)} layers, "
                             f"the text encoder {layers}")
    if nfeats != NFEATS:
        raise InputError(f"{ckpt_path}: the decoder outputs {nfeats} features per frame; temos-viz runs "
                         f"the kit-mmm-xyz model ({NFEATS} rifke features of the MMM skeleton)")
    words = need(state, "textencoder.text_model.embeddings.word_embeddings.weight", ckpt_path, 2)
    positions = need(state, "textencoder.text_model.embeddings.position_embeddings.weight", ckpt_path, 2)
    bert_layers = count_layers(state, "textencoder.text_model.transformer.layer.")
    hidden = need(state, "textencoder.text_model.transformer.layer.0.ffn.lin1.weight", ckpt_path, 2).shape[0]
    dim = words.shape[1]
    if dim % 64 != 0:
        raise InputError(f"{ckpt_path}: DistilBERT width {dim} is not a multiple of 64 (the head size)")
    return {
        "architecture": {"latent_dim": latent, "ff_size": ff,
                         # 4, whatever the run's config says: its num_head key is misspelt and
                         # ignored by the release, so the model was trained with the default 4.
                         "num_heads": 4, "num_layers": layers, "dropout": 0.1,
                         "activation": "gelu", "nfeats": nfeats,
                         "max_frames": int(state.get("motiondecoder.sequence_pos_encoding.pe",
                                                     torch.zeros(5000)).shape[0])},
        "distilbert": {"vocab_size": words.shape[0], "dim": dim, "num_layers": bert_layers,
                       "num_heads": dim // 64, "hidden_dim": hidden,
                       "max_positions": positions.shape[0], "layer_norm_eps": 1e-12},
    }


def select_weights(state, ckpt_path):
    """The tensors the bundle keeps, in checkpoint order, float32 and finite."""
    kept, dropped = OrderedDict(), []
    for name, t in state.items():
        if not isinstance(t, torch.Tensor):
            raise InputError(f"{ckpt_path}: state_dict entry '{name}' is a {type(t).__name__}, not a tensor")
        if name.startswith("_losses."):
            dropped.append(name)
            continue
        if name.endswith("embeddings.position_ids"):
            if not torch.equal(t.reshape(-1).long(), torch.arange(t.numel())):
                raise InputError(f"{ckpt_path}: tensor '{name}' is not 0..{t.numel() - 1}")
            dropped.append(name)
            continue
        if name.endswith("sequence_pos_encoding.pe"):
            if t.dim() != 3 or t.shape[1] != 1:
                raise InputError(f"{ckpt_path}: tensor '{name}' has shape {list(t.shape)}, expected [N, 1, D]")
            diff = (t.float() - sinusoid(t.shape[0], t.shape[2])).abs().max().item()
            if not diff <= 1e-5:
                raise InputError(f"{ckpt_path}: tensor '{name}' differs from the sinusoidal table by "
                                 f"{diff:g}; temos-viz recomputes it, so this checkpoint cannot be converted")
            dropped.append(name)
            continue
        if not t.is_floating_point():
            raise InputError(f"{ckpt_path}: tensor '{name}' has dtype {t.dtype}, expected a float tensor")
        t = t.detach().to(torch.float32).contiguous()
        bad = (~torch.isfinite(t)).nonzero()
        if bad.numel():
            raise InputError(f"{ckpt_path}: tensor '{name}' has a non-finite value at index "
                             f"{bad[0].tolist()}")
        kept[name] = t
    return kept, dropped


def read_stats(stats_dir, name):
    path = os.path.join(stats_dir, name)
    t, _ = load_torch_file(path, "the release's feature statistics")
    if not isinstance(t, torch.Tensor):
        raise InputError(f"{path}: holds a {type(t).__name__}, expected a tensor")
    if t.numel() != NFEATS:
        raise InputError(f"{path}: has shape {list(t.shape)}, expected [{NFEATS}]")
    t = t.reshape(-1).to(torch.float32)
    if not torch.isfinite(t).all():
        raise InputError(f"{path}: has non-finite values")
    return t


def read_vocab(path, vocab_size):
    if not os.path.isfile(path):
        raise InputError(f"{path}: missing (DistilBERT's vocab.txt)")
    with open(path, "rb") as f:
        data = f.read()
    try:
        lines = data.decode("utf-8").split("\n")
    except UnicodeDecodeError as e:
        raise InputError(f"{path}: not UTF-8 text ({e})")
    if lines and lines[-1] == "":
        lines.pop()
    if len(lines) != vocab_size:
        raise InputError(f"{path}: {len(lines)} tokens, but the checkpoint's DistilBERT has {vocab_size} "
                         "word embeddings: use the vocab.txt of distilbert-base-uncased")
    for special in ("[PAD]", "[UNK]", "[CLS]", "[SEP]"):
        if special not in lines:
            raise InputError(f"{path}: lacks the special token {special}")
    md5 = hashlib.md5(data).hexdigest()
    if md5 != OFFICIAL_VOCAB_MD5:
        print(f"convert_temos_checkpoint: warning: {path}: md5 {md5} is not distilbert-base-uncased's "
              f"({OFFICIAL_VOCAB_MD5}); token ids may not match the weights", file=sys.stderr)
    return data


def hydra_facts(run_dir):
    """A few scalars of .hydra/config.yaml (optional), read without a YAML library."""
    path = os.path.join(run_dir, ".hydra", "config.yaml")
    facts = {}
    if not os.path.isfile(path):
        return facts
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            m = re.match(r"\s*(dataname|framerate|latent_dim|ff_size|num_layers|activation):\s*([^#\s]+)", line)
            if m and m.group(1) not in facts:
                facts[m.group(1)] = m.group(2).strip("'\"")
    return facts


# ---- writing ----------------------------------------------------------------------------------

def safetensors_chunks(tensors, metadata):
    """The .safetensors file as a list of byte chunks (header, then each tensor's data as a
    zero-copy view): the 330 MB of weights are never concatenated in memory."""
    if sys.byteorder != "little":
        raise RuntimeError("this converter writes little-endian data and must run on a little-endian CPU")
    header, chunks, offset = {}, [], 0
    for name, t in tensors.items():
        raw = memoryview(t.numpy()).cast("B")
        header[name] = {"dtype": "F32", "shape": list(t.shape), "data_offsets": [offset, offset + raw.nbytes]}
        chunks.append(raw)
        offset += raw.nbytes
    header["__metadata__"] = metadata
    text = json.dumps(header, separators=(",", ":")).encode("utf-8")
    text += b" " * ((8 - len(text) % 8) % 8)  # data starts 8-byte aligned
    return [len(text).to_bytes(8, "little") + text] + chunks


def write_atomically(path, chunks):
    """Writes the chunks to a temporary file in the same directory, renamed over `path` once
    complete: an interrupted conversion never leaves a half-written bundle file."""
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path) or ".", prefix=".tmp-")
    try:
        with os.fdopen(fd, "wb") as f:
            for chunk in chunks:
                f.write(chunk)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; a bundle is meant to be shared
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def f32(x):
    """A float32 value as the shortest decimal that reads back to it (like the C++ writer)."""
    return float("%.9g" % float(x))


def convert(args):
    run_dir, out_dir = args.run, args.out
    ckpt_path = os.path.join(run_dir, "checkpoints", "last.ckpt")
    if not os.path.isdir(run_dir):
        raise InputError(f"{run_dir}: not a directory (expected the run folder "
                         "pretrained_models/kit-mmm-xyz/3l49g7hv)")
    if not os.path.isdir(args.stats):
        raise InputError(f"{args.stats}: not a directory (expected deps/transforms/joints2jfeats/rifke/kit-mmm-xyz)")
    parent = os.path.dirname(os.path.abspath(out_dir))
    if not os.path.isdir(parent):
        raise InputError(f"{out_dir}: its parent directory does not exist")
    if os.path.exists(out_dir) and not os.path.isdir(out_dir):
        raise InputError(f"{out_dir}: exists and is not a directory")
    if os.path.isdir(out_dir) and os.listdir(out_dir) and not args.force:
        raise InputError(f"{out_dir}: exists and is not empty (pass --force to overwrite the bundle files)")

    ckpt, replaced = load_torch_file(ckpt_path, "the run's Lightning checkpoint")
    if isinstance(ckpt, dict) and "state_dict" in ckpt:
        state = ckpt["state_dict"]
    else:
        raise InputError(f"{ckpt_path}: no 'state_dict' inside: not a Lightning checkpoint")
    if not isinstance(state, dict):
        raise InputError(f"{ckpt_path}: 'state_dict' is a {type(state).__name__}, not a dict")

    arch = infer_architecture(state, ckpt_path)
    weights, dropped = select_weights(state, ckpt_path)
    mean = read_stats(args.stats, "jfeats_mean.pt")
    std = read_stats(args.stats, "jfeats_std.pt")
    if not (std > 0).all():
        raise InputError(f"{os.path.join(args.stats, 'jfeats_std.pt')}: has values <= 0")
    vocab = read_vocab(args.vocab, arch["distilbert"]["vocab_size"])

    facts = hydra_facts(run_dir)
    if "framerate" in facts and abs(float(facts["framerate"]) - FPS) > 1e-9:
        raise InputError(f"{run_dir}/.hydra/config.yaml: framerate {facts['framerate']}, temos-viz's "
                         f"features are defined at {FPS} fps")
    with open(ckpt_path, "rb") as f:
        sha = hashlib.sha256(f.read()).hexdigest()
    run_name = os.path.basename(os.path.normpath(run_dir))
    epoch = ckpt.get("epoch", "?")
    step = ckpt.get("global_step", "?")
    provenance = (f"TEMOS official checkpoint {facts.get('dataname', 'kit-mmm-xyz')}/{run_name} "
                  f"(last.ckpt sha256 {sha[:16]}, epoch {epoch}, step {step}), statistics from "
                  f"{os.path.normpath(args.stats)}, converted by tools/convert_temos_checkpoint.py; "
                  f"num_heads 4 as trained (the run's num_head key is ignored by the release)")
    config = OrderedDict([
        ("format", "temos-viz-bundle"),
        ("format_version", FORMAT_VERSION),
        ("provenance", provenance),
        ("weights", "weights.safetensors"),
        ("architecture", arch["architecture"]),
        ("text_encoder", OrderedDict([("kind", "distilbert"), ("distilbert", arch["distilbert"]),
                                      ("files", {"vocab": "vocab.txt"})])),
        ("features", OrderedDict([("kind", "rifke"), ("heading_mode", "official_knees_elbows"),
                                  ("fps", FPS), ("mean", [f32(v) for v in mean.tolist()]),
                                  ("std", [f32(v) for v in std.tolist()])])),
    ])
    chunks = safetensors_chunks(weights, {"format": "pt", "source": f"TEMOS {run_name} last.ckpt"})
    size = sum(memoryview(c).nbytes for c in chunks)

    os.makedirs(out_dir, exist_ok=True)
    write_atomically(os.path.join(out_dir, "weights.safetensors"), chunks)
    write_atomically(os.path.join(out_dir, "vocab.txt"), [vocab])
    write_atomically(os.path.join(out_dir, "config.json"), [(json.dumps(config, indent=2) + "\n").encode()])

    n_params = sum(t.numel() for t in weights.values())
    print(f"wrote {out_dir}: {len(weights)} tensors ({n_params:,} parameters, {size / 1e6:.1f} MB), "
          f"dropped {len(dropped)} (losses, position_ids, pe tables)")
    if replaced and args.verbose:
        print("stand-ins for: " + ", ".join(sorted(replaced)))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--run", required=True, help="official run folder (pretrained_models/kit-mmm-xyz/3l49g7hv)")
    p.add_argument("--stats", required=True, help="deps/transforms/joints2jfeats/rifke/kit-mmm-xyz")
    p.add_argument("--vocab", required=True, help="DistilBERT's vocab.txt (distilbert-base-uncased)")
    p.add_argument("--out", required=True, help="bundle directory to write")
    p.add_argument("--force", action="store_true", help="overwrite the files of an existing bundle")
    p.add_argument("--verbose", action="store_true", help="list the classes replaced by stand-ins")
    args = p.parse_args(argv)
    try:
        convert(args)
    except InputError as e:
        print(f"convert_temos_checkpoint: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
