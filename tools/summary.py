#!/usr/bin/env python3
"""summary.py RUN [RUN...] - a pasteable Markdown summary of training runs beside the paper.

A RUN is a run folder (log.csv, and eval.csv when the run was evaluated). Runs
are grouped by case: the folder name without its "-s<seed>" suffix (runs/case2-s3
is case2); a group of several runs is summarized as mean and spread.

Definitions, the same for every run (cycles are 1-based; a cycle is 5,000 trials):
  trials(c)        successes + collisions + timeouts of cycle c
  plateau          the mean, over the last quarter of the cycles (the last
                   max(1, floor(n/4)) of n cycles), of successes (and, apart, of
                   collisions) per cycle
  reached after    the first cycle c >= 5 whose trailing mean of successes over
                   cycles c-4..c is within 5% of the successes plateau
                   (|mean - plateau| <= 0.05 * plateau); with fewer than 5 cycles,
                   the window is all cycles so far and c >= n
  best cycle       the cycle with the most successes (the earliest on a tie), with
                   its successes and collisions
  steps/trial end  total steps / total trials over the last 5 cycles (all if fewer)
  eval rates       percentages of evaluation starts ending in success, collision or
                   timeout; over the starts labelled reachable, and over all starts.
                   The hand-picked demonstration starts (named motion*) are left
                   out of the rates and reported apart, with their steps.
  arrival speed    mean |th1dot| + |th2dot| (rad/s) at the evaluation's successes
  spread           --spread std (default): mean +- sample standard deviation (n-1);
                   --spread minmax: mean [min-max]. One run: its value.
The paper's row (PAPER-NOTES) follows each case it reports (case1, case2).
"""

import argparse
import math
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rlarm_io  # noqa: E402

PAPER = {
    "case1": dict(plateau_s=3000, plateau_c=1600, reached=60, best=114, best_s=3461,
                  best_c=1473, steps_end=20, motion1=None, motion2=None),
    "case2": dict(plateau_s=4100, plateau_c=700, reached=60, best=113, best_s=4394,
                  best_c=369, steps_end=23, motion1=33, motion2=44),
}
WINDOW = 5
TOL = 0.05


def curve_stats(log):
    """The learning-curve numbers of one cycle log (see the module docstring)."""
    s = log["successes"].astype(float)
    c = log["collisions"].astype(float)
    trials = (log["successes"] + log["collisions"] + log["timeouts"]).astype(float)
    n = len(s)
    tail = max(1, n // 4)
    plateau_s = float(s[-tail:].mean())
    plateau_c = float(c[-tail:].mean())
    w = min(WINDOW, n)
    reached = None
    csum = np.concatenate([[0.0], np.cumsum(s)])
    for k in range(w, n + 1):               # k = cycle number (1-based)
        m = (csum[k] - csum[k - w]) / w
        if abs(m - plateau_s) <= TOL * abs(plateau_s):
            reached = k
            break
    b = int(np.argmax(s))
    e = min(WINDOW, n)
    steps_end = float(log["steps"][-e:].sum() / max(1.0, trials[-e:].sum()))
    return dict(cycles=n, tail=tail, plateau_s=plateau_s, plateau_c=plateau_c, reached=reached,
                best=int(log["cycle"][b]), best_s=int(s[b]), best_c=int(c[b]),
                steps_end=steps_end, trials_end=float(trials[-1]),
                wall_s=float(log["wall_s"].sum()),
                arrival_end=float(np.nanmean(log["arrival_speed"][-e:]))
                if np.isfinite(log["arrival_speed"][-e:]).any() else float("nan"))


def eval_stats(ev):
    """The evaluation numbers of one eval.csv (see the module docstring)."""
    names = ev["start"]
    demo = np.char.startswith(names, "motion")
    rate = ~demo if (~demo).any() else np.ones(len(names), dtype=bool)
    out = {}
    for scope, sel in (("reach", rate & (ev["label"] == "reachable")), ("all", rate)):
        k = int(sel.sum())
        out["n_" + scope] = k
        for o in rlarm_io.OUTCOMES:
            out["%s_%s" % (o, scope)] = (100.0 * float((ev["outcome"][sel] == o).sum()) / k
                                         if k else float("nan"))
    ok = rate & (ev["outcome"] == "success")
    out["arrival"] = float(np.nanmean(ev["arrival_speed"][ok])) if ok.any() else float("nan")
    out["chatter"] = float(ev["torque_change"][ok].mean()) if ok.any() else float("nan")
    out["steps_success"] = float(ev["steps"][ok].mean()) if ok.any() else float("nan")
    for m in ("motion1", "motion2"):
        hit = np.nonzero(names == m)[0]
        out[m] = ((str(ev["outcome"][hit[0]]), int(ev["steps"][hit[0]])) if hit.size else None)
    return out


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


def load_run(path):
    log_path = os.path.join(path, "log.csv")
    r = dict(path=path, name=os.path.basename(os.path.realpath(path)))
    r["case"], r["seed"] = run_case(path)
    r["curve"] = curve_stats(rlarm_io.read_log(log_path))
    ev_path = os.path.join(path, "eval.csv")
    r["eval"] = eval_stats(rlarm_io.read_eval(ev_path)) if os.path.exists(ev_path) else None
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
                aggregate([c["steps_end"] for c in cc], spread, "%.1f")))
        p = PAPER.get(case)
        if p:
            out.append("| paper %s | 1 | 200 | ~%d | ~%d | ~%d | %d: %d, %d | ~%d (cycle 200) |" % (
                case, p["plateau_s"], p["plateau_c"], p["reached"], p["best"], p["best_s"],
                p["best_c"], p["steps_end"]))
    return out


def eval_table(groups, spread):
    out = ["| case | runs | starts (reachable / all) | success % reachable | success % all | "
           "collision % all | timeout % all | arrival speed at success (rad/s) | torque change (Nm/step) | motion1 | motion2 |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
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
            out.append("| %s | %d | %s / %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                ("**%s** (%s)" % (label, "mean ± std" if spread == "std" else "mean [min-max]"))
                if agg else label, len(es),
                aggregate([e["n_reach"] for e in es], spread),
                aggregate([e["n_all"] for e in es], spread),
                aggregate([e["success_reach"] for e in es], spread, "%.1f"),
                aggregate([e["success_all"] for e in es], spread, "%.1f"),
                aggregate([e["collision_all"] for e in es], spread, "%.1f"),
                aggregate([e["timeout_all"] for e in es], spread, "%.1f"),
                aggregate([e["arrival"] for e in es], spread, "%.2f"),
                aggregate([e["chatter"] for e in es], spread, "%.2f"),
                _motion(es[0]["motion1"]) if len(es) == 1 else
                "%d/%d success" % (sum(1 for e in es if e["motion1"] and e["motion1"][0] == "success"), len(es)),
                _motion(es[0]["motion2"]) if len(es) == 1 else
                "%d/%d success" % (sum(1 for e in es if e["motion2"] and e["motion2"][0] == "success"), len(es))))
        p = PAPER.get(case)
        if p:
            m1 = "success, %d steps" % p["motion1"] if p["motion1"] else "-"
            m2 = "success, %d steps" % p["motion2"] if p["motion2"] else "-"
            speed = "\"very high\" (Section 9.3)" if case == "case2" else "-"
            out.append("| paper %s | - | - | - | - | - | - | %s | - | %s | %s |"
                       % (case, speed, m1, m2))
    return out if any_eval else []


def summarize(paths, spread="std"):
    runs, seen = [], set()
    for p in paths:
        real = os.path.realpath(p)
        if real in seen:
            continue
        seen.add(real)
        runs.append(load_run(p))
    groups = {}
    for r in runs:
        groups.setdefault(r["case"], []).append(r)
    order = sorted(groups.items())
    lines = ["Training (per cycle of 5,000 trials; plateau = mean over the last quarter of "
             "cycles; reached = first cycle whose 5-cycle trailing mean of successes is within "
             "5%% of the plateau; spread: %s)" % ("sample std" if spread == "std" else "min-max"),
             ""]
    lines += training_table(order, spread)
    ev = eval_table(order, spread)
    if ev:
        lines += ["", "Evaluation (rates in % of starts; the motion* starts are left out of the rates)", ""]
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
    a = ap.parse_args(argv)
    try:
        print(summarize(a.runs, a.spread))
    except rlarm_io.FormatError as e:
        raise SystemExit("summary: %s" % e)
    return 0


if __name__ == "__main__":
    sys.exit(main())
