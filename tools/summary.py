#!/usr/bin/env python3
"""summary.py RUN [RUN...] - a pasteable Markdown summary of training runs beside the paper.

A RUN is a run folder (log.csv, and eval.csv when the run was evaluated). Runs
are grouped by case: the folder name without its "-s<seed>" suffix (runs/case2-s3
is case2); a group of several runs is summarized as mean and spread.

Every figure of a run (plateau, reached, best cycle, steps per trial, the
evaluation's rates) is `build/rlarm summary --run RUN --json`'s: one definition,
trainer/learn/summary.h, in the README ("Results"). Here only the spread over runs:
  --spread std (default): mean +- sample standard deviation (n-1);
  --spread minmax: mean [min-max]. One run: its value.
The paper's row follows each case it reports (case1, case2).
"""

import argparse
import math
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rlarm_io  # noqa: E402


def pct(k, n):
    return 100.0 * k / n if n else float("nan")


def eval_stats(ev):
    """The table's evaluation numbers from the "eval" of `rlarm summary --json`."""
    if ev is None:
        return None
    r, a = ev["reachable"], ev["all"]
    nan = float("nan")
    m = ev["motions"]
    return dict(n_reach=r["starts"], n_all=a["starts"], success_reach=pct(r["success"], r["starts"]),
                success_all=pct(a["success"], a["starts"]),
                collision_all=pct(a["collision"], a["starts"]),
                timeout_all=pct(a["timeout"], a["starts"]),
                arrival=a["arrival_speed"] if a["arrival_speed"] is not None else nan,
                chatter=a["torque_change"] if a["torque_change"] is not None else nan,
                steps_success=a["steps_success"] if a["steps_success"] is not None else nan,
                **{k: (m[k]["outcome"], m[k]["steps"]) if k in m else None
                   for k in ("motion1", "motion2")})


def run_case(path):
    """(case, seed or None) from a run folder's name, e.g. case2-s3 -> (case2, 3)."""
    name = os.path.basename(os.path.realpath(path).rstrip("/"))
    m = re.match(r"^(?P<case>.+?)-s(?P<seed>\d+)$", name)
    return (m.group("case"), int(m.group("seed"))) if m else (name, None)


def aggregate(values, spread="std", fmt="%.0f"):
    """Text for values over runs: one value, mean +- std, or mean [min-max]."""
    v = np.array([x for x in values if x is not None and not
                  (isinstance(x, float) and math.isnan(x))], dtype=float)
    if v.size == 0:
        return "-"
    if v.size == 1:
        return fmt % v[0]
    if spread == "minmax":
        return "%s [%s-%s]" % (fmt % v.mean(), fmt % v.min(), fmt % v.max())
    return "%s ± %s" % (fmt % v.mean(), fmt % v.std(ddof=1))


def _motion(m):
    if m is None:
        return "-"
    return "%s, %d steps" % m


def load_run(path, rlarm=None):
    r = dict(path=path, name=os.path.basename(os.path.realpath(path)))
    r["case"], r["seed"] = run_case(path)
    s = rlarm_io.summary(rlarm, path)
    r["curve"], r["eval"] = s["curve"], eval_stats(s["eval"])
    # the paper's row belongs to the group named after its preset (not rigid-s1, soft-s1)
    r["paper"] = s["paper"] if s["preset"] == r["case"] else None
    return r


def training_table(groups, spread):
    out = ["| case | runs | cycles | plateau successes | plateau collisions | reached after "
           "(cycle) | best cycle: successes, collisions | steps/trial at end |",
           "|---|---|---|---|---|---|---|---|"]
    for case, runs in groups:
        cs = [r["curve"] for r in runs]
        rows = [(r["name"], [r["curve"]]) for r in runs] if len(runs) > 1 else []
        rows.append((case if len(runs) > 1 else runs[0]["name"], cs))
        for label, cc in rows:
            agg = label == case and len(runs) > 1
            out.append("| %s | %s | %s | %s | %s | %s | %s: %s, %s | %s |" % (
                ("**%s** (%s)" % (label, "mean ± std" if spread == "std" else "mean [min-max]"))
                if agg else label,
                len(cc), aggregate([c["cycles"] for c in cc], spread),
                aggregate([c["plateau_s"] for c in cc], spread),
                aggregate([c["plateau_c"] for c in cc], spread),
                aggregate([c["reached"] for c in cc], spread)
                if all(c["reached"] for c in cc) else
                ("never" if len(cc) == 1 else "%d of %d never" % (sum(not c["reached"] for c in cc), len(cc))),
                aggregate([c["best"] for c in cc], spread),
                aggregate([c["best_s"] for c in cc], spread),
                aggregate([c["best_c"] for c in cc], spread),
                aggregate([c["steps_per_trial"] for c in cc], spread, "%.1f")))
        p = runs[0]["paper"]
        if p:
            out.append("| paper %s | 1 | 200 | ~%d | ~%d | ~%d | %d: %d, %d | ~%d (cycle 200) |" % (
                case, p["plateau_s"], p["plateau_c"], p["reached"], p["best"], p["best_s"],
                p["best_c"], p["steps_per_trial"]))
    return out


def eval_table(groups, spread):
    out = ["| case | runs | starts (reachable / all) | success % reachable | success % all | "
           "collision % all | timeout % all | steps at success | arrival speed at success (rad/s) | "
           "torque change (Nm/step) | motion1 | motion2 |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    any_eval = False
    for case, runs in groups:
        runs = [r for r in runs if r["eval"] is not None]
        if not runs:
            continue
        any_eval = True
        rows = [(r["name"], [r]) for r in runs] if len(runs) > 1 else []
        rows.append((case if len(runs) > 1 else runs[0]["name"], runs))
        for label, rr in rows:
            es = [r["eval"] for r in rr]
            agg = label == case and len(runs) > 1
            out.append("| %s | %d | %s / %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                ("**%s** (%s)" % (label, "mean ± std" if spread == "std" else "mean [min-max]"))
                if agg else label, len(es),
                aggregate([e["n_reach"] for e in es], spread),
                aggregate([e["n_all"] for e in es], spread),
                aggregate([e["success_reach"] for e in es], spread, "%.1f"),
                aggregate([e["success_all"] for e in es], spread, "%.1f"),
                aggregate([e["collision_all"] for e in es], spread, "%.1f"),
                aggregate([e["timeout_all"] for e in es], spread, "%.1f"),
                aggregate([e["steps_success"] for e in es], spread, "%.1f"),
                aggregate([e["arrival"] for e in es], spread, "%.2f"),
                aggregate([e["chatter"] for e in es], spread, "%.2f"),
                _motion(es[0]["motion1"]) if len(es) == 1 else
                "%d/%d success" % (sum(1 for e in es if e["motion1"] and e["motion1"][0] == "success"), len(es)),
                _motion(es[0]["motion2"]) if len(es) == 1 else
                "%d/%d success" % (sum(1 for e in es if e["motion2"] and e["motion2"][0] == "success"), len(es))))
        p = runs[0]["paper"]
        if p:
            m1, m2 = ("success, %d steps" % p["motions"][m] if m in p["motions"] else "-"
                      for m in ("motion1", "motion2"))
            speed = "\"very high\" (Section 9.3)" if case == "case2" else "-"
            out.append("| paper %s | - | - | - | - | - | - | - | %s | - | %s | %s |"
                       % (case, speed, m1, m2))
    return out if any_eval else []


def summarize(paths, spread="std", rlarm=None):
    runs, seen = [], set()
    for p in paths:
        real = os.path.realpath(p)
        if real in seen:
            continue
        seen.add(real)
        runs.append(load_run(p, rlarm))
    groups = {}
    for r in runs:
        groups.setdefault(r["case"], []).append(r)
    order = sorted(groups.items())
    lines = ["Training (per cycle; the definitions of `rlarm summary`, README \"Results\"; "
             "spread: %s)" % ("sample std" if spread == "std" else "min-max"), ""]
    lines += training_table(order, spread)
    ev = eval_table(order, spread)
    if ev:
        lines += ["", "Evaluation (rates in % of the starts of the fixed set, motions included)", ""]
        lines += ev
    for case, rs in order:
        cyc = sorted(set(r["curve"]["cycles"] for r in rs))
        if len(cyc) > 1:
            lines += ["", "Note: the %s runs have different numbers of cycles (%s): one may still "
                      "be training; its mean mixes unequal runs." % (case, ", ".join(map(str, cyc)))]
        noeval = [r["name"] for r in rs if r["eval"] is None]
        if noeval:
            lines += ["", "Note: no eval.csv in %s." % ", ".join(noeval)]
    if "case1" in groups and "case2" in groups:
        a = np.mean([r["curve"]["plateau_s"] for r in groups["case1"]])
        b = np.mean([r["curve"]["plateau_s"] for r in groups["case2"]])
        if a > 0:
            lines += ["", "Case 2 vs Case 1 plateau successes: %+.0f%% (paper: over +20%%, "
                      "4,100 vs 3,000)" % (100.0 * (b - a) / a)]
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 epilog="Definitions: see the docstring of tools/summary.py.")
    ap.add_argument("runs", nargs="+", metavar="RUN", help="run folder with log.csv")
    ap.add_argument("--spread", choices=("std", "minmax"), default="std")
    ap.add_argument("--rlarm", default=None, help="the trainer (default build/rlarm)")
    a = ap.parse_args(argv)
    try:
        print(summarize(a.runs, a.spread, a.rlarm))
    except rlarm_io.FormatError as e:
        raise SystemExit("summary: %s" % e)
    return 0


if __name__ == "__main__":
    sys.exit(main())
