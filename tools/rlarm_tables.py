"""rlarm_tables - read a trained-tables file (OUT/tables.bin) and evaluate its CMAC.

The file format is trainer/io/tables.h's, taken from tables_format.json beside this
file (`build/rlarm tables-format`, from the header's one field list; make check
compares the two). The lookup is include/rlarm_cmac.h's, in float32 arithmetic as
the C code does it, vectorized over any number of states:

    t = Tables.load("runs/last/tables.bin")   # checks magic, version, sizes, CRC-32
    out = t.read(x)       # x[..., 4] = (theta1, theta1dot, theta2, theta2dot)
    V, mu1, mu2, s1, s2 = np.moveaxis(out, -1, 0)
    t.run                 # a checkpoint's run record by name (trials, log_crc,
                          # log_bytes), None for tables

Quantization of input i (per state, float32): fine cell
    f = floor((x - lo) * (K / width))  clamped to [0, K*q - 1], NaN -> 0,
element of tiling k = min((f + k) // K, q - 1). The cell of tiling k is
    direct  (size >= K * prod(q)): k * prod(q) + sum_i elem_i * stride_i,
            stride_0 = 1, stride_{i+1} = stride_i * q_i;
    hashed  (otherwise):  fmix32(FNV-1a-32 over the words k, elem_0..elem_{N-1}) & (size-1).
A function's output is the sum, in tiling order 0..K-1, of its K weights.
"""

import json
import os
import struct
import zlib

import numpy as np


def _load_format(fn):
    """The tables layout of a trainer build, as its `rlarm tables-format` printed it:
    tools/tables_format.json (build/rlarm, two joints), tools/tables_format3.json
    (build/rlarm3), tools/tables_format_goal.json (build/rlarm-goal: two joints and
    two goal inputs, the header ending in goal_enc and goal_link). The per-input
    fields (lo, width, q) and the functions grow with the inputs, so each build has
    its own."""
    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), fn)) as fh:
        return json.load(fh)


# by (joints, goal inputs)
FORMATS = {(2, 0): _load_format("tables_format.json"), (3, 0): _load_format("tables_format3.json"),
           (2, 2): _load_format("tables_format_goal.json")}
FORMAT = FORMATS[(2, 0)]  # the two-joint build's, the default of the writers below
MAGIC = FORMAT["magic"].encode("ascii") + b"\0"
VERSION = FORMAT["version"]
KINDS = dict(enumerate(FORMAT["kinds"]))
MODELS = dict(enumerate(FORMAT["models"]))
GOAL_ENCS = {0: "error", 1: "abs"}  # rlarm_goal.h's GOAL_ENC_ERROR, GOAL_ENC_ABS
FUNC_NAMES = tuple(FORMAT["functions"])
JOINTS = FORMAT["joints"]
HEADER_BYTES = FORMAT["header_bytes"]
RUN_BYTES = FORMAT["run_bytes"]
_CODE = {"u32": "I", "u64": "Q", "f32": "f"}        # struct's codes
_DTYPE = {"u32": "<u4", "u64": "<u8", "f32": "<f4"}  # numpy's
# header fields whose Python name differs (a keyword, or the paper's letters)
_ATTR = {"lambda": "lambda_", "k": "K", "funcs": "F"}


def func_names(joints=JOINTS):
    """A cell's functions in the trainer's order: V, mu1..muJ, sigma1..sigmaJ."""
    return tuple(FORMATS[(joints, 0)]["functions"])


def goal_inputs_of(fmt):
    """The goal inputs of a build's format: 2 when its header has the goal fields."""
    return 2 if any(f["name"] == "goal_enc" for f in fmt["fields"]) else 0


FNV_OFFSET = 2166136261
FNV_PRIME = 16777619
M32 = 0xFFFFFFFF


class TablesError(ValueError):
    """A tables file that is truncated, corrupted, of another version or inconsistent."""


def fnv1a_fmix32(words):
    """The cmac_hash of rlarm_cmac.h, vectorized: words is an integer array
    [..., N+1] (k, elem_0, ..., elem_{N-1}); returns uint64 values < 2^32."""
    w = np.asarray(words, dtype=np.uint64)
    h = np.full(w.shape[:-1], FNV_OFFSET, dtype=np.uint64)
    m = np.uint64(M32)
    for j in range(w.shape[-1]):
        h = ((h ^ w[..., j]) * np.uint64(FNV_PRIME)) & m
    h ^= h >> np.uint64(16)
    h = (h * np.uint64(0x85EBCA6B)) & m
    h ^= h >> np.uint64(13)
    h = (h * np.uint64(0xC2B2AE35)) & m
    h ^= h >> np.uint64(16)
    return h


class Tables:
    """A tables file: meta data in attributes, weights as w[cell, function] float32."""

    def __init__(self, meta, weights):
        self.__dict__.update(meta)
        self.w = weights

    # ---- reading -----------------------------------------------------------------
    @classmethod
    def load(cls, path):
        try:
            with open(path, "rb") as fh:
                data = fh.read()
        except OSError as e:
            raise TablesError("%s: cannot open: %s" % (path, e.strerror)) from None
        return cls.frombytes(data, name=str(path))

    @classmethod
    def frombytes(cls, data, name="tables"):
        def need(n, what):
            if len(data) < n:
                raise TablesError("%s: truncated: %d bytes, %s needs %d" % (name, len(data), what, n))

        # the fields up to the layout arrays stand where they stand in every build
        at = {f["name"]: f["offset"] for f in FORMAT["fields"]}
        need(at["lo"], "the header")
        kind, joints, funcs, size = (struct.unpack_from("<I", data, at[k])[0]
                                     for k in ("kind", "joints", "funcs", "size"))
        cands = [(g, f) for (j, g), f in sorted(FORMATS.items()) if j == joints]
        if not cands:
            raise TablesError("%s: %d joints, this reader knows %s" % (
                name, joints, ", ".join(str(j) for j in sorted({j for j, _ in FORMATS}))))
        # a goal build's header is longer (two more inputs, the goal fields); the file's
        # length tells which (the headers differ by 36 bytes, never a whole number of
        # cells of 4 * F bytes)
        def length(f):
            run_b = f["run_bytes"] if KINDS.get(kind) == "checkpoint" else 0
            return f["header_bytes"] + 4 * size * funcs + run_b + 4
        goal, fmt = next(((g, f) for g, f in cands if length(f) == len(data)), cands[0])
        need(fmt["header_bytes"], "the header")
        h = unpack_header(data, fmt)
        if h["magic"] != MAGIC:
            raise TablesError("%s: bad magic %r, expected %r: not an rlarm tables file"
                              % (name, h["magic"], MAGIC))
        version, kind, joints, K, F, size, hashed = (h[k] for k in (
            "version", "kind", "joints", "k", "funcs", "size", "hashed"))
        if version != fmt["version"]:
            raise TablesError("%s: format version %d, this reader knows version %d for %d joints"
                              % (name, version, fmt["version"], joints))
        if kind not in KINDS:
            raise TablesError("%s: kind %d is not 0 (tables) or 1 (checkpoint)" % (name, kind))
        if F != 1 + 2 * joints:
            raise TablesError("%s: %d functions per cell, expected 1 + 2 * %d" % (name, F, joints))
        if not 1 <= K <= 64:
            raise TablesError("%s: K = %d not in 1..64" % (name, K))
        N = 2 * joints + goal
        # a checkpoint carries its run record (trials, log CRC, log bytes) after the weights
        run = fmt["run_bytes"] if KINDS.get(kind) == "checkpoint" else 0
        total = fmt["header_bytes"] + 4 * size * F + run + 4
        if len(data) != total:
            raise TablesError("%s: %d bytes, a file of %d cells x %d functions has %d"
                              % (name, len(data), size, F, total))
        crc_stored = struct.unpack_from("<I", data, total - 4)[0]
        crc = zlib.crc32(data[:total - 4]) & M32
        if crc != crc_stored:
            raise TablesError("%s: CRC-32 mismatch: stored 0x%08x, computed 0x%08x (corrupted file)"
                              % (name, crc_stored, crc))
        lo, width = h["lo"], h["width"]
        q = h["q"].astype(np.int64)
        preset = h["preset"].split(b"\0", 1)[0].decode("ascii", "replace")
        w = np.frombuffer(data, "<f4", size * F, fmt["header_bytes"]).astype(np.float32).reshape(size, F)
        # the run record, by name (None in a tables file)
        run_record = (unpack_fields(fmt["run_fields"], data, fmt["header_bytes"] + 4 * size * F)
                      if run else None)

        if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(width)) and np.all(width > 0)):
            raise TablesError("%s: lo must be finite and width finite and > 0" % name)
        if np.any(q < 1) or np.any(q > 65535):
            raise TablesError("%s: q must be in 1..65535, is %s" % (name, q.tolist()))
        cells = int(np.prod(q))
        want_hashed = 1 if size < K * cells else 0
        if size == 0 or hashed != want_hashed:
            raise TablesError("%s: hashed = %d but size %d %s K * prod(q) = %d"
                              % (name, hashed, size, "<" if want_hashed else ">=", K * cells))
        if hashed and size & (size - 1):
            raise TablesError("%s: hashed table of %d cells: not a power of two" % (name, size))
        stride = np.ones(N, dtype=np.int64)
        for i in range(1, N):
            stride[i] = stride[i - 1] * q[i - 1]
        meta = {_ATTR.get(k, k): v for k, v in h.items() if k != "magic"}
        meta.update(name=name, kind=KINDS[kind], N=N, lo=lo.copy(), width=width.copy(), q=q,
                    cells=cells, stride=stride, scale=(np.float32(K) / width).astype(np.float32),
                    preset=preset, model=MODELS.get(h["model"], str(h["model"])), crc=crc,
                    run=run_record, goal_inputs=goal)
        if goal:
            if h["goal_enc"] not in GOAL_ENCS:
                raise TablesError("%s: goal_enc %d is not 0 (error) or 1 (abs)" % (name, h["goal_enc"]))
            if not (np.all(np.isfinite(h["goal_link"])) and np.all(h["goal_link"] > 0)):
                raise TablesError("%s: goal_link must be finite and > 0" % name)
        return cls(meta, w)

    # ---- the CMAC ----------------------------------------------------------------
    def elements(self, x):
        """Elements [..., K, N] of states x[..., N] (float32 arithmetic)."""
        x = np.asarray(x, dtype=np.float32)
        if x.shape[-1] != self.N:
            raise ValueError("states need %d inputs, got %d" % (self.N, x.shape[-1]))
        K = self.K
        with np.errstate(invalid="ignore", over="ignore"):
            f = np.floor((x - self.lo) * self.scale)          # float32 throughout
        f = np.where(np.isnan(f), np.float32(0), f)
        f = np.clip(f, 0, (K * self.q - 1).astype(np.float32)).astype(np.int64)
        k = np.arange(K).reshape((K, 1))
        e = (f[..., None, :] + k) // K                          # [..., K, N]
        return np.minimum(e, self.q - 1)

    def tiles(self, x):
        """The K cells [..., K] (int64, each < size) of states x[..., N]."""
        e = self.elements(x)
        k = np.arange(self.K, dtype=np.int64)
        if not self.hashed:
            return k * self.cells + (e * self.stride).sum(axis=-1)
        words = np.concatenate([np.broadcast_to(k[:, None], e.shape[:-1] + (1,)), e], axis=-1)
        return (fnv1a_fmix32(words) & np.uint64(self.size - 1)).astype(np.int64)

    def read(self, x):
        """All F function outputs [..., F] (float32) at states x[..., N]."""
        t = self.tiles(x)
        out = self.w[t[..., 0]].copy()
        for k in range(1, self.K):
            out += self.w[t[..., k]]                            # tiling order, float32
        return out

    def describe(self):
        return ("%s: %s, preset %s, model %s, K=%d, q=%s, %d cells (%s), %d cycles"
                % (self.name, self.kind, self.preset or "?", self.model, self.K,
                   "x".join(str(v) for v in self.q), self.size,
                   "hashed" if self.hashed else "direct", self.cycles))


def unpack_fields(fields, data, base=0):
    """Fields (a FORMAT list, offsets from base) of data by name: numbers (numpy
    arrays for fields of several), bytes for chr fields."""
    h = {}
    for f in fields:
        n, off = f["count"], base + f["offset"]
        if f["type"] == "chr":
            h[f["name"]] = bytes(data[off:off + n])
        elif n == 1:
            h[f["name"]] = struct.unpack_from("<" + _CODE[f["type"]], data, off)[0]
        else:
            h[f["name"]] = np.frombuffer(data, _DTYPE[f["type"]], n, off).copy()
    return h


def unpack_header(data, fmt=FORMAT):
    """The header fields of data by name (unpack_fields of fmt's list)."""
    return unpack_fields(fmt["fields"], data)


def pack_header(h, fmt=FORMAT):
    """The header bytes of fields h (by fmt's names; chr fields NUL padded)."""
    b = bytearray()
    for f in fmt["fields"]:
        n, v = f["count"], h[f["name"]]
        if f["type"] == "chr":
            b += bytes(v)[:n].ljust(n, b"\0")
        else:
            b += struct.pack("<%d%s" % (n, _CODE[f["type"]]), *np.atleast_1d(v).tolist())
    assert len(b) == fmt["header_bytes"]
    return bytes(b)


PARAM_NAMES = ("alpha", "beta", "lambda", "gamma", "sigma_init", "sigma_min", "sigma_max",
               "mu_max")


def write_tables(path_or_none, *, K, lo, width, q, size, weights, kind=0,
                 preset="test", scenario_hash=0, model=0, dt=0.02, torque_max=20.0,
                 params=(0.1, 0.1, 0.5, 0.95, 10.0, 1.0, 10.0, 20.0), queue_len=5, seed=1,
                 cycles=0, version=VERSION, crc=None, goal=None):
    """Write (and return) a tables file in trainer/io/tables.h's format: for tests and
    for tools that make tables. weights is [size, 1 + 2*joints]. crc=None computes it.
    goal=(enc, links): a goal build's file (lo, width, q then have 2J + 2 inputs)."""
    F = len(FUNC_NAMES)
    fmt = FORMATS[(JOINTS, 2 if goal else 0)]
    extra = dict(goal_enc=goal[0], goal_link=np.float32(goal[1])) if goal else {}
    hashed = 1 if size < K * int(np.prod(q)) else 0
    h = dict(magic=MAGIC, version=version, kind=kind, joints=JOINTS, k=K, funcs=F, size=size,
             hashed=hashed, lo=np.float32(lo), width=np.float32(width), q=q,
             preset=preset.encode("ascii")[:15], scenario_hash=scenario_hash, model=model, dt=dt,
             torque_max=torque_max, queue_len=queue_len, seed=seed, cycles=cycles,
             prng_state=0x853C49E6748FEA9B, prng_inc=0xDA3E39CB94B95BDB, prng_spare=0.0,
             prng_has_spare=0, **dict(zip(PARAM_NAMES, params)), **extra)
    b = bytearray(pack_header(h, fmt))
    b += np.asarray(weights, "<f4").reshape(size, F).tobytes()
    b += struct.pack("<I", (zlib.crc32(bytes(b)) & M32) if crc is None else crc)
    if path_or_none is not None:
        with open(path_or_none, "wb") as fh:
            fh.write(b)
    return bytes(b)


def per_joint(v):
    """A learning constant as text: "%g", or "%g/%g/..." joint by joint (files of more
    than two joints hold beta, sigma_init, sigma_min, sigma_max and mu_max per joint)."""
    return "/".join("%g" % x for x in np.atleast_1d(v))


def main(argv=None):
    import argparse
    ap = argparse.ArgumentParser(description="Check a tables file and print its meta data; "
                                 "with --at, print the five functions at states.")
    ap.add_argument("tables")
    ap.add_argument("--at", action="append", default=[], metavar="TH1,TH1DOT,TH2,TH2DOT")
    a = ap.parse_args(argv)
    try:
        t = Tables.load(a.tables)
    except TablesError as e:
        raise SystemExit("rlarm_tables: %s" % e)
    print(t.describe())
    print("alpha %g beta %s lambda %g gamma %g sigma in [%s, %s] |mu| <= %s, crc 0x%08x"
          % (t.alpha, per_joint(t.beta), t.lambda_, t.gamma, per_joint(t.sigma_min),
             per_joint(t.sigma_max), per_joint(t.mu_max), t.crc))
    for s in a.at:
        x = np.array([float(v) for v in s.split(",")])
        print(s, " ".join("%s=%.6g" % kv for kv in zip(func_names(t.joints), t.read(x))))


if __name__ == "__main__":
    main()
