"""synth - fake run folders in the trainer's formats, for the tests and for trying the
figures before real runs exist. Nothing here is a result: the curves, tables and
motions are made up (smooth shapes with the paper's rough levels).

    python3 tools/tests/synth.py DIR [--case case2] [--seed 1] [--cycles 200]
"""

import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import rlarm_geom  # noqa: E402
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
    (a1, b1), (a2, b2) = rlarm_geom.Scenario().ik()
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
                                     preset=case, cycles=200)


def synth_motion(start, goal, n, event="success"):
    """A smooth made-up motion from start to goal in n steps, as a trace dict."""
    s = np.linspace(0.0, 1.0, n + 1)
    ease = 0.5 - 0.5 * np.cos(math.pi * s)
    th1 = start[0] + (goal[0] - start[0]) * ease - 0.25 * np.sin(math.pi * s)
    th2 = start[1] + (goal[1] - start[1]) * ease
    dt = 0.02
    d1 = np.gradient(th1, dt)
    d2 = np.gradient(th2, dt)
    tau1 = 15 * np.sin(7 * s) * np.cos(3 * s)
    tau2 = -10 * np.sin(5 * s + 1)
    tau1[-1] = tau2[-1] = 0
    V = 20 + 60 * s ** 2
    ex, ey, tx, ty = rlarm_geom.fk(th1, th2)
    ev = ["none"] * n + [event]
    return dict(step=np.arange(n + 1), t=np.arange(n + 1) * dt, theta1=th1, theta1dot=d1,
                theta2=th2, theta2dot=d2, tau1=tau1, tau2=tau2, V=V, elbow_x=ex, elbow_y=ey,
                tip_x=tx, tip_y=ty, event=np.array(ev))


def write_trace(path, tr):
    with open(path, "w") as fh:
        fh.write(",".join(rlarm_io.TRACE_COLUMNS) + "\n")
        for i in range(len(tr["step"])):
            fh.write("%d,%.4f,%s,%s\n" % (
                tr["step"][i], tr["t"][i],
                ",".join("%.6f" % tr[c][i] for c in rlarm_io.TRACE_COLUMNS[2:-1]),
                tr["event"][i]))


def synth_eval(path, seed=1, n=300):
    """Random free starts, labelled by the numpy cspace, with made-up outcomes."""
    rng = np.random.default_rng(seed)
    scn = rlarm_geom.Scenario()
    t1, t2, lab = rlarm_geom.cspace_numpy(scn, 120)
    rows = []
    while len(rows) < n:
        a = rng.uniform(scn.th_min[0], scn.th_max[0])
        b = rng.uniform(scn.th_min[1], scn.th_max[1])
        i = min(119, int((a - scn.th_min[0]) / (scn.th_max[0] - scn.th_min[0]) * 120))
        j = min(119, int((b - scn.th_min[1]) / (scn.th_max[1] - scn.th_min[1]) * 120))
        if lab[i, j] == 0:
            continue
        label = "reachable" if lab[i, j] == 2 else "trapped"
        if label == "trapped":
            out = "timeout"
        else:
            out = rng.choice(["success", "collision", "timeout"], p=[0.82, 0.14, 0.04])
        steps = {"success": rng.integers(10, 45), "collision": rng.integers(3, 30),
                 "timeout": 100}[out]
        sp = "%.3f" % rng.uniform(2, 9) if out == "success" else ""
        rows.append(("rand%04d" % len(rows), a, b, label, out, steps, sp, rng.uniform(0, 9)))
    rows.append(("motion1", 0.9, -1.6, "reachable", "success", 33, "7.100", 4.0))
    rows.append(("motion2", 1.3, 0.3, "reachable", "success", 44, "6.400", 5.0))
    with open(path, "w") as fh:
        fh.write(",".join(rlarm_io.EVAL_COLUMNS) + "\n")
        for r in rows:
            fh.write("%s,%.5f,%.5f,%s,%s,%d,%s,%.4f\n" % r)


def make_run(folder, case="case2", seed=1, cycles=200, tables=True):
    os.makedirs(folder, exist_ok=True)
    synth_log(os.path.join(folder, "log.csv"), case, cycles, seed)
    if tables:
        synth_tables(os.path.join(folder, "tables.bin"), case)
    synth_eval(os.path.join(folder, "eval.csv"), seed)
    ik = rlarm_geom.Scenario().ik()
    write_trace(os.path.join(folder, "trace_motion1.csv"), synth_motion((0.9, -1.6), ik[0], 33))
    write_trace(os.path.join(folder, "trace_motion2.csv"), synth_motion((1.3, 0.3), ik[1], 44))
    with open(os.path.join(folder, "summary.txt"), "w") as fh:
        fh.write("synthetic run (tools/tests/synth.py): not a result\n")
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
