"""synth - fake run folders in the trainer's formats, for the tests and for trying the
figures before real runs exist. Nothing here is a result: the curves and tables are
made up (smooth shapes with the paper's rough levels); the evaluation and the motions
are build/rlarm's `eval` of the made-up tables.

    python3 tools/tests/synth.py DIR [--case case2] [--seed 1] [--cycles 200]
"""

import math
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import rlarm_io  # noqa: E402
import rlarm_tables  # noqa: E402

LEVELS = {"case1": (3000, 1600, 20), "case2": (4100, 700, 23)}


def write_log(path, successes, collisions, steps, limit_share=0.3, trials=5000):
    successes = np.asarray(successes, dtype=np.int64)
    collisions = np.asarray(collisions, dtype=np.int64)
    steps = np.asarray(steps, dtype=np.int64)
    with open(path, "w") as fh:
        fh.write(",".join(rlarm_io.LOG_COLUMNS) + "\n")
        for i, (s, c, st) in enumerate(zip(successes, collisions, steps)):
            lim = int(c * limit_share)
            fh.write("%d,%d,%d,%d,%d,%.4f,%d,%d,%d,%.4f,%.3f\n" % (
                i + 1, s, c, trials - s - c, st, 10.0 * s / trials, c - lim, lim, 3,
                4.0 + 2.0 * math.exp(-i / 40.0), 0.2))


def synth_log(path, case="case2", cycles=200, seed=1):
    rng = np.random.default_rng(seed)
    s_top, c_top, st_top = LEVELS.get(case, LEVELS["case2"])
    c = np.arange(1, cycles + 1)
    rise = 1 - np.exp(-c / 18.0)
    s = 300 + (s_top - 300) * rise + rng.normal(0, 60, cycles)
    col = 4200 - (4200 - c_top) * rise + rng.normal(0, 50, cycles)
    s = np.clip(s, 0, 5000).astype(int)
    col = np.clip(col, 0, 5000 - s).astype(int)
    steps_trial = st_top + 30 * np.exp(-c / 50.0)
    write_log(path, s, col, (steps_trial * 5000).astype(int))


def synth_tables(path, case="case2", size=None):
    """A tables file whose V has peaks at both IK solutions (the higher at (2)), and smooth
    mu, sigma: each cell's weights are the target functions at the tile's centre / K."""
    K = 4
    if case == "case1":
        qp, wp = 6, 1.0
    else:
        qp, wp = 12, 0.5
    lo = np.array([math.pi / 4, -12.0, -3 * math.pi / 4, -12.0], dtype=np.float32)
    width = np.array([wp, 4.0, wp, 4.0], dtype=np.float32)
    q = np.array([qp, 6, qp, 6])
    cells = int(np.prod(q))
    size = size or K * cells
    F = 5
    w = np.zeros((size, F), dtype=np.float32)
    k, e0, e1, e2, e3 = np.meshgrid(np.arange(K), *[np.arange(v) for v in q], indexing="ij")
    e = np.stack([e0, e1, e2, e3], axis=-1).reshape(-1, 4)
    k = k.reshape(-1)
    centre = lo + (e * K - k[:, None] + K / 2.0) * width / K
    th1, th2 = centre[:, 0], centre[:, 2]
    scn = rlarm_io.scenario()
    (a1, b1), (a2, b2) = scn.ik
    v = (55 * np.exp(-((th1 - a1) ** 2 + (th2 - b1) ** 2) / 0.5)
         + 80 * np.exp(-((th1 - a2) ** 2 + (th2 - b2) ** 2) / 0.5)
         + 10 * np.exp(-((th1 - 3.6) ** 2) / 2.0))
    mu1 = 18 * np.tanh(3.6 - th1) * np.cos(th2)
    mu2 = 15 * np.sin(2 * th2 + th1)
    s1 = 5.5 + 4.5 * np.cos(th1 + th2)
    s2 = 1.0 + 9.0 * np.exp(-((th1 - a2) ** 2 + (th2 - b2) ** 2) / 0.8)
    vals = np.stack([v, mu1, mu2, s1, s2], axis=-1) / K
    if size >= K * cells:
        idx = k * cells + (e * np.array([1, q[0], q[0] * q[1], q[0] * q[1] * q[2]])).sum(-1)
        w[idx] = vals
    else:
        words = np.concatenate([k[:, None], e], axis=-1)
        idx = (rlarm_tables.fnv1a_fmix32(words) & np.uint64(size - 1)).astype(np.int64)
        np.add.at(w, idx, vals.astype(np.float32))
    return rlarm_tables.write_tables(path, K=K, lo=lo, width=width, q=q, size=size, weights=w,
                                     preset=case, cycles=200, scenario_hash=scn.hash)


def make_run(folder, case="case2", seed=1, cycles=200, tables=True):
    os.makedirs(folder, exist_ok=True)
    synth_log(os.path.join(folder, "log.csv"), case, cycles, seed)
    if tables:
        tb = os.path.join(folder, "tables.bin")
        synth_tables(tb, case)
        # eval.csv, trace_motion1.csv, trace_motion2.csv and summary.txt
        subprocess.run([rlarm_io.RLARM, "eval", "--tables", tb, "--out", folder], check=True,
                       stdout=subprocess.DEVNULL)
    return folder


if __name__ == "__main__":
    import argparse
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--case", default="case2")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--cycles", type=int, default=200)
    a = ap.parse_args()
    make_run(a.dir, a.case, a.seed, a.cycles)
