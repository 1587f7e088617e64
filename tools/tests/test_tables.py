"""The tables reader and the CMAC lookup, on tiny tables files the tests write."""
import os
import shutil
import subprocess
import zlib

import numpy as np
import pytest

import rlarm_tables
from rlarm_tables import Tables, TablesError, write_tables

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
K = 4
LO = [0.0, 0.0, 0.0, 0.0]
WIDTH = [1.0, 1.0, 1.0, 1.0]
Q = [2, 2, 2, 2]          # K * prod(q) = 64 cells direct


def tiny(tmp_path, size=64, **kw):
    """Weights w[cell, f] = 10 * cell + f: every output is computable by hand."""
    w = (10.0 * np.arange(size)[:, None] + np.arange(5)[None, :]).astype(np.float32)
    p = tmp_path / "tables.bin"
    data = write_tables(str(p), K=K, lo=LO, width=WIDTH, q=Q, size=size, weights=w, **kw)
    return p, data


def test_header_and_crc(tmp_path):
    p, data = tiny(tmp_path)
    assert data[:8] == b"RLARMTB\0"
    assert len(data) == 188 + 64 * 5 * 4 + 4
    assert int.from_bytes(data[-4:], "little") == zlib.crc32(data[:-4])
    assert zlib.crc32(b"123456789") == 0xCBF43926          # the CRC tables.h names
    t = Tables.load(p)
    assert (t.K, t.size, t.hashed, t.preset, t.cycles) == (4, 64, 0, "test", 0)
    assert t.q.tolist() == Q and t.stride.tolist() == [1, 2, 4, 8]
    assert t.sigma_min == 1.0 and t.sigma_max == 10.0 and t.mu_max == 20.0
    assert t.w[3, 2] == 32.0


def test_direct_lookup_by_hand(tmp_path):
    t = Tables.load(tiny(tmp_path)[0])
    # fine cells floor(4x): 1, 2, 0, 3. Elements min((f+k)//4, 1), k = 0..3:
    #   in0: 0 0 0 1   in1: 0 0 1 1   in2: 0 0 0 0   in3: 0 1 1 1
    # cells k*16 + e0 + 2 e1 + 4 e2 + 8 e3: 0, 24, 42, 59
    x = np.array([0.3, 0.6, 0.05, 0.99])
    assert t.tiles(x).tolist() == [0, 24, 42, 59]
    assert t.read(x).tolist() == [1250.0 + 4 * f for f in range(5)]


def test_clamping_nan_and_inf(tmp_path):
    t = Tables.load(tiny(tmp_path)[0])
    # -5 -> fine 0, NaN -> 0, +inf -> 7, 100 -> 7: elements 0, 0, 1, 1 in every tiling
    x = np.array([-5.0, np.nan, np.inf, 100.0])
    assert t.tiles(x).tolist() == [12, 28, 44, 60]
    assert t.read(x)[0] == 1440.0


def test_vectorized_shape(tmp_path):
    t = Tables.load(tiny(tmp_path)[0])
    x = np.zeros((3, 7, 4))
    assert t.read(x).shape == (3, 7, 5)
    assert t.tiles(x).shape == (3, 7, 4)


def test_hash_vectors():
    # the vectors of tests/check_cmac.c, computed independently of the C code
    words = [[0, 0, 0, 0, 0], [1, 2, 3, 4, 5], [3, 11, 5, 11, 5], [2, 65535, 0, 1, 7]]
    got = rlarm_tables.fnv1a_fmix32(np.array(words)).tolist()
    assert got == [0xC8FCED69, 0xCB0B8497, 0x6A399853, 0x8A5BE27F]


def scalar_hash(words):
    h = 2166136261
    for w in words:
        h = ((h ^ w) * 16777619) & 0xFFFFFFFF
    h ^= h >> 16
    h = (h * 0x85EBCA6B) & 0xFFFFFFFF
    h ^= h >> 13
    h = (h * 0xC2B2AE35) & 0xFFFFFFFF
    return h ^ (h >> 16)


def test_hashed_lookup(tmp_path):
    p, _ = tiny(tmp_path, size=8)                  # 8 < 64: hashed, masked by 7
    t = Tables.load(p)
    assert t.hashed == 1
    x = np.array([0.3, 0.6, 0.05, 0.99])
    elems = [[0, 0, 0, 0], [0, 0, 0, 1], [0, 1, 0, 1], [1, 1, 0, 1]]
    want = [scalar_hash([k] + e) & 7 for k, e in enumerate(elems)]
    assert t.tiles(x).tolist() == want
    assert t.read(x)[0] == 10.0 * sum(want)


def test_rejects_corruption(tmp_path):
    p, data = tiny(tmp_path)
    bad = bytearray(data)
    bad[200] ^= 0x40
    with pytest.raises(TablesError, match="CRC-32"):
        Tables.frombytes(bytes(bad))
    with pytest.raises(TablesError, match="magic"):
        Tables.frombytes(b"NOTATBL\0" + data[8:])
    with pytest.raises(TablesError, match="bytes"):
        Tables.frombytes(data[:-10])
    with pytest.raises(TablesError, match="truncated"):
        Tables.frombytes(data[:20])
    with pytest.raises(TablesError, match="version 2"):
        Tables.frombytes(write_tables(None, K=K, lo=LO, width=WIDTH, q=Q, size=64,
                                      weights=np.zeros((64, 5)), version=2))
    with pytest.raises(TablesError, match="power of two"):
        Tables.frombytes(write_tables(None, K=K, lo=LO, width=WIDTH, q=Q, size=12,
                                      weights=np.zeros((12, 5))))
    with pytest.raises(TablesError, match="cannot open"):
        Tables.load(str(tmp_path / "missing.bin"))


PROBE = r"""
#include <stdio.h>
#include <stdlib.h>
#include "rlarm_cmac.h"
int main(int argc, char **argv) {
    float lo[4] = {0.785398f, -12.0f, -2.356194f, -12.0f}, width[4] = {0.5f, 4.0f, 0.5f, 4.0f};
    uint32_t q[4] = {12, 6, 12, 6};
    cmac_layout_t L;
    if (cmac_layout_init(&L, lo, width, q, (uint32_t)atol(argv[1])) != 0) return 2;
    float x[4];
    while (scanf("%f %f %f %f", &x[0], &x[1], &x[2], &x[3]) == 4) {
        uint32_t t[RLARM_CMAC_K];
        cmac_tiles(&L, x, t);
        for (int k = 0; k < RLARM_CMAC_K; k++) printf("%u ", (unsigned)t[k]);
        printf("\n");
    }
    return 0;
}
"""


@pytest.mark.skipif(not (shutil.which("gcc") and os.path.exists(
    os.path.join(ROOT, "firmware/core/cmac.c"))), reason="needs gcc and firmware/core/cmac.c")
@pytest.mark.parametrize("size", [20736, 4096])
def test_agrees_with_c(tmp_path, size):
    """The numpy lookup gives the C core's tiles bit for bit (direct and hashed)."""
    src = tmp_path / "probe.c"
    src.write_text(PROBE)
    exe = tmp_path / "probe"
    subprocess.run(["gcc", "-std=c99", "-O1", "-ffp-contract=off", "-I", os.path.join(ROOT, "include"),
                    str(src), os.path.join(ROOT, "firmware/core/cmac.c"), "-o", str(exe), "-lm"],
                   check=True)
    rng = np.random.default_rng(7)
    x = np.column_stack([rng.uniform(0.0, 6.5, 400), rng.uniform(-15, 15, 400),
                         rng.uniform(-3, 3, 400), rng.uniform(-15, 15, 400)]).astype(np.float32)
    # also the fine-cell edges, where float rounding matters
    edge = (np.float32(0.785398) + np.arange(48, dtype=np.float32) * np.float32(0.125))
    x = np.vstack([x, np.column_stack([edge, edge * 0 + 0.5, edge - 3, edge * 0])]).astype(np.float32)
    text = "\n".join(" ".join(repr(float(v)) for v in row) for row in x)
    out = subprocess.run([str(exe), str(size)], input=text, capture_output=True, text=True,
                         check=True).stdout.split()
    want = np.array(out, dtype=np.int64).reshape(-1, 4)
    w = np.zeros((size, 5), dtype=np.float32)
    t = Tables.frombytes(write_tables(None, K=4, lo=[0.785398, -12.0, -2.356194, -12.0],
                                      width=[0.5, 4.0, 0.5, 4.0], q=[12, 6, 12, 6], size=size,
                                      weights=w))
    assert t.hashed == (size < 20736)
    np.testing.assert_array_equal(t.tiles(x), want)


@pytest.mark.skipif(not os.environ.get("RLARM"), reason="needs RLARM=build/rlarm")
def test_checkpoint_run_record(tmp_path):
    """A checkpoint's run record (after the weights) is the trials per cycle and the
    length and CRC-32 of the log it was written after; a tables file has none."""
    out = tmp_path / "run"
    subprocess.run([os.environ["RLARM"], "train", "--cycles", "2", "--trials", "20", "--size",
                    "4096", "--out", str(out)], check=True, capture_output=True)
    log = (out / "log.csv").read_bytes()
    c = Tables.load(str(out / "checkpoint.bin"))
    assert c.kind == "checkpoint" and c.cycles == 2
    assert c.run == {"trials": 20, "log_crc": zlib.crc32(log) & 0xFFFFFFFF,
                     "log_bytes": len(log)}
    assert Tables.load(str(out / "tables.bin")).run is None
