"""rlarm_tables - read a trained-tables file (OUT/tables.bin) and evaluate its CMAC.

The file format is trainer/io/tables.h's; the lookup is include/rlarm_cmac.h's, in
float32 arithmetic as the C code does it, vectorized over any number of states:

    t = Tables.load("runs/last/tables.bin")   # checks magic, version, sizes, CRC-32
    out = t.read(x)       # x[..., 4] = (theta1, theta1dot, theta2, theta2dot)
    V, mu1, mu2, s1, s2 = np.moveaxis(out, -1, 0)

Quantization of input i (per state, float32): fine cell
    f = floor((x - lo) * (K / width))  clamped to [0, K*q - 1], NaN -> 0,
element of tiling k = min((f + k) // K, q - 1). The cell of tiling k is
    direct  (size >= K * prod(q)): k * prod(q) + sum_i elem_i * stride_i,
            stride_0 = 1, stride_{i+1} = stride_i * q_i;
    hashed  (otherwise):  fmix32(FNV-1a-32 over the words k, elem_0..elem_{N-1}) & (size-1).
A function's output is the sum, in tiling order 0..K-1, of its K weights.
"""

import struct
import zlib

import numpy as np

MAGIC = b"RLARMTB\0"
VERSION = 1
KINDS = {0: "tables", 1: "checkpoint"}
MODELS = {0: "paper", 1: "rigid"}
FUNC_NAMES = ("V", "mu1", "mu2", "sigma1", "sigma2")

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

        need(36, "the header")
        if data[:8] != MAGIC:
            raise TablesError("%s: bad magic %r, expected %r: not an rlarm tables file"
                              % (name, data[:8], MAGIC))
        version, kind, joints, K, F, size, hashed = struct.unpack_from("<7I", data, 8)
        if version != VERSION:
            raise TablesError("%s: format version %d, this reader knows version %d"
                              % (name, version, VERSION))
        if kind not in KINDS:
            raise TablesError("%s: kind %d is not 0 (tables) or 1 (checkpoint)" % (name, kind))
        if not 1 <= joints <= 8:
            raise TablesError("%s: joints %d not in 1..8" % (name, joints))
        if F != 1 + 2 * joints:
            raise TablesError("%s: %d functions per cell, expected 1 + 2 * %d" % (name, F, joints))
        if not 1 <= K <= 64:
            raise TablesError("%s: K = %d not in 1..64" % (name, K))
        N = 2 * joints
        head = 36 + 12 * N + 16 + 4 + 4 + 4 + 4 + 32 + 4 + 8 + 4 + 8 + 8 + 4 + 4
        # a checkpoint carries its run record (trials, log CRC, log bytes) after the weights
        run = 16 if kind == 1 else 0
        total = head + 4 * size * F + run + 4
        need(head, "the header")
        if len(data) != total:
            raise TablesError("%s: %d bytes, a file of %d cells x %d functions has %d"
                              % (name, len(data), size, F, total))
        crc_stored = struct.unpack_from("<I", data, total - 4)[0]
        crc = zlib.crc32(data[:total - 4]) & M32
        if crc != crc_stored:
            raise TablesError("%s: CRC-32 mismatch: stored 0x%08x, computed 0x%08x (corrupted file)"
                              % (name, crc_stored, crc))
        off = 36
        lo = np.frombuffer(data, "<f4", N, off); off += 4 * N
        width = np.frombuffer(data, "<f4", N, off); off += 4 * N
        q = np.frombuffer(data, "<u4", N, off).astype(np.int64); off += 4 * N
        preset = data[off:off + 16].split(b"\0", 1)[0].decode("ascii", "replace"); off += 16
        scenario_hash, model = struct.unpack_from("<2I", data, off); off += 8
        dt, torque_max = struct.unpack_from("<2f", data, off); off += 8
        params = struct.unpack_from("<8f", data, off); off += 32
        queue_len, = struct.unpack_from("<I", data, off); off += 4
        seed, = struct.unpack_from("<Q", data, off); off += 8
        cycles, = struct.unpack_from("<I", data, off); off += 4
        off += 8 + 8 + 4 + 4  # PRNG state: not needed here
        assert off == head
        w = np.frombuffer(data, "<f4", size * F, head).astype(np.float32).reshape(size, F)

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
        names = ("alpha", "beta", "lambda_", "gamma", "sigma_init", "sigma_min", "sigma_max",
                 "mu_max")
        meta = dict(name=name, version=version, kind=KINDS[kind], joints=joints, K=K, F=F,
                    N=N, size=size, hashed=hashed, lo=lo.copy(), width=width.copy(), q=q,
                    cells=cells, stride=stride,
                    scale=(np.float32(K) / width).astype(np.float32),
                    preset=preset, scenario_hash=scenario_hash,
                    model=MODELS.get(model, str(model)), dt=dt, torque_max=torque_max,
                    queue_len=queue_len, seed=seed, cycles=cycles, crc=crc)
        meta.update(zip(names, params))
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


def write_tables(path_or_none, *, K, lo, width, q, size, weights, joints=2, kind=0,
                 preset="test", scenario_hash=0, model=0, dt=0.02, torque_max=20.0,
                 params=(0.1, 0.1, 0.5, 0.95, 10.0, 1.0, 10.0, 20.0), queue_len=5, seed=1,
                 cycles=0, version=VERSION, crc=None):
    """Write (and return) a tables file in trainer/io/tables.h's format: for tests and
    for tools that make tables. weights is [size, 1 + 2*joints]. crc=None computes it."""
    N = 2 * joints
    F = 1 + 2 * joints
    cells = int(np.prod(q))
    hashed = 1 if size < K * cells else 0
    b = bytearray(MAGIC)
    b += struct.pack("<7I", version, kind, joints, K, F, size, hashed)
    b += np.asarray(lo, "<f4").tobytes() + np.asarray(width, "<f4").tobytes()
    b += np.asarray(q, "<u4").tobytes()
    b += preset.encode("ascii")[:15].ljust(16, b"\0")
    b += struct.pack("<2I2f", scenario_hash, model, dt, torque_max)
    b += struct.pack("<8f", *params)
    b += struct.pack("<IQI", queue_len, seed, cycles)
    b += struct.pack("<QQfI", 0x853C49E6748FEA9B, 0xDA3E39CB94B95BDB, 0.0, 0)
    w = np.asarray(weights, "<f4").reshape(size, F)
    assert len(b) == 36 + 12 * N + 104
    b += w.tobytes()
    b += struct.pack("<I", (zlib.crc32(bytes(b)) & M32) if crc is None else crc)
    if path_or_none is not None:
        with open(path_or_none, "wb") as fh:
            fh.write(b)
    return bytes(b)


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
    print("alpha %g beta %g lambda %g gamma %g sigma in [%g, %g] |mu| <= %g, crc 0x%08x"
          % (t.alpha, t.beta, t.lambda_, t.gamma, t.sigma_min, t.sigma_max, t.mu_max, t.crc))
    for s in a.at:
        x = np.array([float(v) for v in s.split(",")])
        print(s, " ".join("%s=%.6g" % kv for kv in zip(FUNC_NAMES, t.read(x))))


if __name__ == "__main__":
    main()
