#!/usr/bin/env python3
"""bench_lean.py - rlarm's whole training loop against the lean single-file loop.

Runs `rlarm train --preset case2 --cycles N --seed S` (checkpoints, log and all)
and the yardstick `lean_loop train N S 0` alternately, PAIRS times, and prints
each one's steps per second, their medians and the median of the per-pair ratios
rlarm / lean. Steps are what each program counted (rlarm: the sum of log.csv's
steps column; the lean loop: its TOTAL line); times are each process's CPU time
(user + system, from the kernel's accounting of the child), so that other jobs
on a shared machine slow the figures less. Nothing here is a test.
"""
import argparse
import csv
import os
import re
import resource
import statistics
import subprocess
import sys


def cpu_run(cmd):
    """Run cmd, return (stdout, CPU seconds it used)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    res = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if res.returncode != 0:
        sys.exit(f"bench_lean: {' '.join(cmd)} failed ({res.returncode}): {res.stderr.strip()}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return res.stdout, cpu


def rlarm_rate(rlarm, cycles, seed, out):
    _, cpu = cpu_run([rlarm, "train", "--preset", "case2", "--cycles", str(cycles),
                      "--seed", str(seed), "--out", out, "--force"])
    with open(os.path.join(out, "log.csv"), encoding="ascii") as f:
        steps = sum(int(r["steps"]) for r in csv.DictReader(f))
    return steps / cpu


def lean_rate(lean, cycles, seed):
    text, cpu = cpu_run([lean, "train", str(cycles), str(seed), "0"])
    m = re.search(r"^TOTAL .*\bsteps=(\d+)", text, re.M)
    if not m:
        sys.exit(f"bench_lean: no TOTAL line with steps= in the output of {lean}")
    return int(m.group(1)) / cpu


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rlarm", default="build/rlarm")
    ap.add_argument("--lean", required=True, help="the built lean loop")
    ap.add_argument("--cycles", type=int, default=20, choices=range(1, 201), metavar="1..200")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--pairs", type=int, default=5, choices=range(1, 51), metavar="1..50")
    ap.add_argument("--out", default="build/bench-lean", help="rlarm's run folder (replaced)")
    a = ap.parse_args()
    rl, le = [], []
    for p in range(a.pairs):
        rl.append(rlarm_rate(a.rlarm, a.cycles, a.seed, a.out))
        le.append(lean_rate(a.lean, a.cycles, a.seed))
        print(f"  pair {p + 1}/{a.pairs}: rlarm {rl[-1] * 1e-6:.2f} M steps/s, "
              f"lean {le[-1] * 1e-6:.2f} M steps/s, ratio {rl[-1] / le[-1]:.2f}", flush=True)
    ratio = statistics.median(r / l for r, l in zip(rl, le))
    print(f"case2 training, {a.cycles} cycles of seed {a.seed}, {a.pairs} alternating pairs, "
          f"CPU time, medians:")
    print(f"  rlarm train (checks every 1 cm, checkpoints, log): "
          f"{statistics.median(rl) * 1e-6:.2f} M steps/s")
    print(f"  lean loop (checks per substep, no files):          "
          f"{statistics.median(le) * 1e-6:.2f} M steps/s")
    print(f"  ratio rlarm / lean (median of the pairs): {ratio:.2f}  (target >= 0.8, aim 1.0)")


if __name__ == "__main__":
    main()
