#!/usr/bin/env python3
"""figures.py - data files and gnuplot figures of rlarm runs (Tham & Prager 1992, Figs 4-21).

    figures.py --run runs/last [--compare RUN...] [--tablesize CSV] [--out runs/figures]
               [--rlarm build/rlarm] [--scenario FILE] [--format png|svg]
    figures.py --copy-main DIR [--out runs/figures]    copy the main figures (README)

For each run (RUN/log.csv, tables.bin, eval.csv, trace_<start>.csv), into OUT, each
titled with the paper's figure it stands for (PAPER_FIGURE; Case 1 runs: 4-7, Case 2
runs: 8-21):
    <run>_learning        successes, collisions, timeouts, steps/70 per cycle (Figs 4, 8)
    <run>_V               V(theta1, theta2) at th1dot = th2dot = 0.5 rad/s (Figs 5, 9)
    <run>_mu, <run>_sigma mu1, mu2 and sigma1, sigma2 the same way (Figs 6, 7, 10, 11)
    <run>_workspace_<start>  the arm at every step of a traced motion (Figs 12, 17)
    <run>_trace_<start>   joint positions, velocities, torques and V per step (Figs 13-16, 18-21)
    <run>_cspace          blocked / trapped / reachable configurations and the
                          evaluation's starts by outcome (not in the paper)
The scenario, the geometry, the configuration space and the paper's numbers are
build/rlarm's (`rlarm scenario`, `rlarm cspace`, `rlarm summary --json`).
and, over runs:
    learning_compare      Case 1 and Case 2 on the same axes (mean and min-max over seeds)
    tablesize             evaluation success rate against flash bytes (firmware study)
and for a goal run (--goal RUN: build/rlarm-goal's preset goal, Section 9.2):
    <run>_learning        its learning curve (each trial to its own drawn D)
    <run>_goalmap         greedy success over the destination grid of its eval.csv, per
                          destination over its reachable starts, with the obstacles
    <run>_goaltraj        tip paths from one start (motion2) to GOAL_DESTS (eval --dest)
    <run>_goaljump        a moving destination: D jumps at step GOAL_JUMP (eval --jump)
Data files go to OUT/data/, one per figure, whitespace separated with a header comment.
"""

import argparse
import math
import os
import shutil
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import rlarm_io  # noqa: E402
import rlarm_tables  # noqa: E402
from summary import run_case  # noqa: E402

GP = os.path.join(HERE, "gnuplot")
SURF_RATE = 0.5       # th1dot = th2dot for the surfaces, rad/s (Section 8.3)
CASE_TITLE = {"case1": "Case 1 (0.25 rad)", "case2": "Case 2 (0.125 rad)",
              "case2-3link": "three links, Case 2 per joint (0.125 rad), hashed",
              "goal": "any destination (the error D - tip as input), each trial to a drawn D"}
OUTCOME_STYLE = ("success", "collision", "timeout")
# The paper's figure each of ours stands for, by (figure, case); the motions are
# Case 2's (Section 8.4).
PAPER_FIGURE = {("learning", "case1"): "4", ("V", "case1"): "5", ("mu", "case1"): "6",
                ("sigma", "case1"): "7", ("learning", "case2"): "8", ("V", "case2"): "9",
                ("mu", "case2"): "10", ("sigma", "case2"): "11",
                ("workspace_motion1", "case2"): "12", ("trace_motion1", "case2"): "13-16",
                ("workspace_motion2", "case2"): "17", ("trace_motion2", "case2"): "18-21"}


def paper_label(what, case):
    """"Paper Fig. N: " for the figure of ours that stands for the paper's, else ""."""
    n = PAPER_FIGURE.get((what, case))
    return ("Paper Fig%s %s: " % ("s." if "-" in n else ".", n)) if n else ""


def esc(s):
    """Text for a gnuplot enhanced-mode string in single quotes."""
    return str(s).replace("'", "''").replace("_", "\\_").replace("^", "\\^").replace("@", "\\@")


class Plotter:
    def __init__(self, out, fmt="png", gnuplot="gnuplot", verbose=True):
        self.out = out
        self.data = os.path.join(out, "data")
        self.fmt = fmt
        self.gnuplot = gnuplot
        self.made = []
        self.verbose = verbose
        os.makedirs(self.data, exist_ok=True)

    def path(self, name):
        return os.path.join(self.data, name)

    def plot(self, script, name, **var):
        """Run tools/gnuplot/<script>.gp with string variables var, writing OUT/name.fmt."""
        target = os.path.join(self.out, "%s.%s" % (name, self.fmt))
        var = dict(var, out=target, term=self.fmt)
        for i, n in enumerate(var.pop("names", "").split("|"), 1):
            var["name%d" % i] = n
        defs = "; ".join("%s='%s'" % (k, str(v).replace("'", "''")) for k, v in var.items())
        cmd = [self.gnuplot, "-e", defs, os.path.join(GP, script + ".gp")]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0 or not os.path.exists(target) or os.path.getsize(target) == 0:
            sys.stderr.write(r.stderr)
            raise SystemExit("figures: gnuplot %s.gp failed for %s" % (script, target))
        # gnuplot warnings (e.g. empty ranges) are worth seeing, not fatal
        for line in r.stderr.splitlines():
            if line.strip() and "no valid points" not in line and not line.startswith(" "):
                sys.stderr.write("figures: gnuplot %s: %s\n" % (script, line))
        self.made.append(target)
        if self.verbose:
            print("figures: wrote %s" % target)
        return target


def write_table(path, header, cols, fmt="%.6g"):
    cols = [np.asarray(c) for c in cols]
    with open(path, "w") as fh:
        fh.write("# " + " ".join(header) + "\n")
        for row in zip(*cols):
            fh.write(" ".join(fmt % v if not isinstance(v, (str, np.str_)) else v
                              for v in row) + "\n")
    return path


# ---- learning curves ---------------------------------------------------------------
def learning(p, run, name, case, log, paper):
    d = p.path("%s_learning.dat" % name)
    trials = log["successes"] + log["collisions"] + log["timeouts"]
    write_table(d, ("cycle", "successes", "collisions", "timeouts", "steps/70", "steps/trial"),
                (log["cycle"], log["successes"], log["collisions"], log["timeouts"],
                 log["steps"] / 70.0, log["steps"] / np.maximum(trials, 1)))
    pp = paper or {}
    return p.plot("learning", "%s_learning" % name, dat=d,
                  ttl="%sLearning curves, %s: %s (%d cycles)"
                  % (paper_label("learning", case), esc(CASE_TITLE.get(case, case)), esc(name),
                     len(log["cycle"])),
                  paper_s=pp.get("plateau_s", ""), paper_c=pp.get("plateau_c", ""))


def compare(p, runs):
    """Case 1 and Case 2 (and any other case) on one axes: mean and min-max over seeds."""
    groups = {}
    for r in runs:
        if not os.path.exists(os.path.join(r, "log.csv")):
            continue
        groups.setdefault(run_case(r)[0], {})[os.path.realpath(r)] = r
    if not groups:
        print("figures: no runs for the Case 1 / Case 2 comparison: skipped")
        return None
    files, titles, runs_text = [], [], []
    for case in sorted(groups):
        logs = [(r, rlarm_io.read_log(os.path.join(r, "log.csv"))) for r in groups[case].values()]
        n = max(len(l["cycle"]) for _, l in logs)
        for r, l in logs:
            if len(l["cycle"]) < n:
                print("figures: %s has %d cycles, its case %d: left out of the overlay "
                      "(still training?)" % (r, len(l["cycle"]), n))
        logs = [l for _, l in logs if len(l["cycle"]) == n]
        S = np.array([l["successes"][:n] for l in logs], dtype=float)
        C = np.array([l["collisions"][:n] for l in logs], dtype=float)
        T = np.array([l["steps"][:n] / 70.0 for l in logs], dtype=float)
        d = p.path("compare_%s.dat" % case)
        write_table(d, ("cycle", "succ_mean", "succ_min", "succ_max", "coll_mean", "coll_min",
                        "coll_max", "steps70_mean"),
                    (np.arange(1, n + 1), S.mean(0), S.min(0), S.max(0), C.mean(0), C.min(0),
                     C.max(0), T.mean(0)))
        files.append(d)
        k = len(logs)
        titles.append(CASE_TITLE.get(case, case))
        runs_text.append("%s: %s" % (case, "1 run" if k == 1 else
                                     "mean of %d seeds, band = min-max" % k))
    return p.plot("compare", "learning_compare", files=" ".join(files),
                  names="|".join(esc(t) for t in titles),
                  ttl="Learning curves: Case 1 and Case 2 (successes solid, collisions dashed, "
                  "steps/70 dotted)", sub=esc("; ".join(runs_text)))


# ---- surfaces ------------------------------------------------------------------------
def nice_step(lo, hi, n=12):
    span = max(hi - lo, 1e-9) / n
    mag = 10 ** math.floor(math.log10(span))
    for m in (1, 2, 2.5, 5, 10):
        if m * mag >= span:
            return m * mag
    return 10 * mag


def surfaces(p, name, case, tables, scn, grid):
    """The surfaces over the configuration-space grid (`rlarm cspace`), blocked cells marked."""
    t1, t2, lab = grid[:3]
    T1, T2 = np.meshgrid(t1, t2, indexing="ij")
    x = np.stack([T1, np.full_like(T1, SURF_RATE), T2, np.full_like(T1, SURF_RATE)], axis=-1)
    out = tables.read(x).astype(float)
    blocked = lab == rlarm_io.CSPACE_BLOCKED
    d = p.path("%s_surface.dat" % name)
    with open(d, "w") as fh:
        fh.write("# theta1 theta2 V mu1 mu2 sigma1 sigma2 blocked  (th1dot = th2dot = %g rad/s)\n"
                 % SURF_RATE)
        for i in range(len(t1)):
            for j in range(len(t2)):
                fh.write("%.5f %.5f %.5g %.5g %.5g %.5g %.5g %d\n"
                         % ((t1[i], t2[j]) + tuple(out[i, j]) + (blocked[i, j],)))
            fh.write("\n")
    ik = scn.ik
    ikd = p.path("%s_ik.dat" % name)
    with open(ikd, "w") as fh:
        fh.write("# theta1 theta2 label: the two IK solutions of D\n")
        for k, (a, b) in enumerate(ik, 1):
            fh.write("%.4f %.4f \"IK (%d)\"\n" % (a, b, k))
    free = ~blocked
    V = out[..., 0]
    for k, (a, b) in enumerate(ik, 1):
        v = tables.read(np.array([a, SURF_RATE, b, SURF_RATE]))[0]
        print("figures: %s: V at IK (%d) (%.3f, %.3f) = %.2f" % (name, k, a, b, v))
    i, j = np.unravel_index(np.argmax(np.where(free, V, -np.inf)), V.shape)
    print("figures: %s: V's maximum over free configurations: %.2f at (%.3f, %.3f)"
          % (name, V[i, j], t1[i], t2[j]))
    label = "%s: %s" % (esc(CASE_TITLE.get(case, case)), esc(name))
    made = []
    vf = V[free] if free.any() else V.ravel()
    lo, hi = float(vf.min()), float(vf.max())
    st = nice_step(lo, hi)
    made.append(p.plot("surface", "%s_V" % name, dat=d, ik=ikd, cols="3",
                       names="V(x), expected return",
                       ttl="%sEvaluation function V(x) over (θ_1, θ_2) at dθ_1/dt = dθ_2/dt = %g rad/s, %s" % (paper_label("V", case), SURF_RATE, label),
                       pal="seq", cb="%g:%g" % (lo, hi), cstep="%g" % st, clev="%g,%g,%g" % (
                           math.floor(lo / st) * st, st, hi), unit=""))
    m = max(1e-6, float(np.abs(out[..., 1:3][free]).max()) if free.any() else 1.0)
    st = nice_step(-m, m)
    made.append(p.plot("surface", "%s_mu" % name, dat=d, ik=ikd, cols="4 5",
                       names="μ_1(x), mean torque of joint 1 (Nm)|μ_2(x), mean torque of joint 2 (Nm)",
                       ttl="%sPolicy means μ_1, μ_2 over (θ_1, θ_2) at dθ_1/dt = dθ_2/dt = %g rad/s, %s"
                       % (paper_label("mu", case), SURF_RATE, label), pal="div", cb="%g:%g" % (-m, m),
                       cstep="%g" % st, clev="%g,%g,%g" % (-math.floor(m / st) * st, st, m), unit="Nm"))
    smin = float(tables.sigma_min) if np.isfinite(tables.sigma_min) else float(out[..., 3:5].min())
    smax = float(tables.sigma_max) if np.isfinite(tables.sigma_max) else float(out[..., 3:5].max())
    if smax <= smin:
        smax = smin + 1
    st = nice_step(smin, smax)
    made.append(p.plot("surface", "%s_sigma" % name, dat=d, ik=ikd, cols="6 7",
                       names="σ_1(x), torque std of joint 1 (Nm)|σ_2(x), torque std of joint 2 (Nm)",
                       ttl="%sPolicy standard deviations σ_1, σ_2 over (θ_1, θ_2) at dθ_1/dt = dθ_2/dt = %g "
                       "rad/s, %s" % (paper_label("sigma", case), SURF_RATE, label), pal="seq", cb="%g:%g" % (smin, smax),
                       cstep="%g" % st, clev="%g,%g,%g" % (smin, st, smax), unit="Nm"))
    return made


# ---- workspace and traces ------------------------------------------------------------
def scene(p, scn, dests=None, fname="scene.gp"):
    """A gnuplot include drawing the scenario: obstacles, wedge, destination, reach.
    dests: [(x, y, label)] instead of the scenario's D (none: [])."""
    g = p.path(fname)
    dests = [scn.dest + ("D",)] if dests is None else dests
    colours = ("#e08080", "#8c8ce0", "#80c080", "#d0b060", "#60b0c0", "#c080c0", "#a0a0a0",
               "#b0c060")
    with open(g, "w") as fh:
        fh.write("# the scenario: %s\n" % scn.source)
        for k, (lab, (x0, y0, x1, y1)) in enumerate(scn.obstacles):
            fh.write("set object %d rect from %g,%g to %g,%g fc rgb '%s' fs solid 0.85 border lc "
                     "rgb '#404040' behind\n" % (k + 1, x0, y0, x1, y1, colours[k % 8]))
            fh.write("set label %d '%s' at %g,%g center front font ',13'\n"
                     % (k + 1, lab, (x0 + x1) / 2, (y0 + y1) / 2))
        r = 0.30
        a, b = scn.th_min[0], scn.th_max[0]   # link 1 may not point within the wedge
        pts = [(0, 0)] + [(r * math.sin(t), -r * math.cos(t))
                          for t in np.linspace(b - 2 * math.pi, a, 13)] + [(0, 0)]
        fh.write("set object 20 polygon from %s fc rgb '#c8c8c8' fs pattern 4 border lc rgb "
                 "'#808080' behind\n" % " to ".join("%g,%g" % q for q in pts))
        fh.write("set label 20 'joint-1 limit' at 0,-0.33 center front textcolor rgb '#606060'\n")
        for k, (x, y, lab) in enumerate(dests):
            fh.write("set object %d circle at %g,%g size %g fs empty border lc rgb '#000000' "
                     "dt 2 lw 1.5 front\n" % (40 + k, x, y, scn.tol))
            fh.write("set label %d '%s' at %g,%g left front font ',12'\n"
                     % (40 + k, esc(lab), x + scn.tol + 0.01, y + 0.01))
        fh.write("set object 22 circle at 0,0 size %g fs empty border lc rgb '#c0c0c0' behind\n"
                 % sum(scn.links))
    return g


def describe_start(tr):
    ex, ey, tx, ty = (tr[c][0] for c in ("elbow_x", "elbow_y", "tip_x", "tip_y"))
    return "tip (%.2f, %.2f) m" % (tx, ty)


def motion(p, run, name, case, start, tr, scn, scene_gp, paper):
    n = len(tr["step"]) - 1
    ev = rlarm_io.trace_outcome(tr)
    joints = ("elbow", "wrist", "tip") if "wrist_x" in tr else ("elbow", "tip")
    arm = p.path("%s_arm_%s.dat" % (name, start))
    with open(arm, "w") as fh:
        fh.write("# x y step: the arm (shoulder, %s) at every step, one block each\n"
                 % ", ".join(joints))
        for k in range(n + 1):
            fh.write("0 0 %d\n" % k + "".join("%.5f %.5f %d\n" % (tr[j + "_x"][k], tr[j + "_y"][k], k)
                                               for j in joints) + "\n")
    tip = write_table(p.path("%s_tip_%s.dat" % (name, start)), ("tip_x", "tip_y", "step"),
                      (tr["tip_x"], tr["tip_y"], tr["step"]))
    ends = p.path("%s_ends_%s.dat" % (name, start))
    with open(ends, "w") as fh:
        for k in (0, n):
            fh.write("0 0\n" + "".join("%.5f %.5f\n" % (tr[j + "_x"][k], tr[j + "_y"][k])
                                        for j in joints) + "\n\n")
    steps = (paper or {}).get("motions", {}).get(start)
    paper = " (paper's Motion %s: %d steps)" % (start[-1], steps) if steps else ""
    where = {"motion1": "start between B and C, top right",
             "motion2": "start below C, on the right"}.get(start, "start %s" % describe_start(tr))
    what = "%s after %d steps" % (ev if ev != "none" else "still going", n)
    ttl = ("%s, %s: %s; %s%s" % (esc(name), esc(start), esc(where), what, paper))
    made = [p.plot("workspace", "%s_workspace_%s" % (name, start), arm=arm, tip=tip, ends=ends,
                   scene=scene_gp, nsteps=str(n), event=ev,
                   ttl=paper_label("workspace_" + start, case) + "Workspace: " + ttl,
                   start=", ".join("θ_%d = %.2f" % (j, tr["theta%d" % j][0])
                                   for j in range(1, len(joints) + 1)) + " rad")]
    if "wrist_x" in tr:
        return made  # trace.gp draws two joints; the three-link trace stays in the CSV
    tdat = write_table(p.path("%s_trace_%s.dat" % (name, start)),
                       ("step", "theta1", "theta2", "theta1dot", "theta2dot", "tau1", "tau2", "V"),
                       (tr["step"], tr["theta1"], tr["theta2"], tr["theta1dot"], tr["theta2dot"],
                        tr["tau1"], tr["tau2"], tr["V"]))
    # torques: applied from row k over step k -> k+1; the last row acts no more
    k = np.arange(n + 1)
    t1 = np.append(tr["tau1"][:n], tr["tau1"][n - 1] if n else 0)
    t2 = np.append(tr["tau2"][:n], tr["tau2"][n - 1] if n else 0)
    taud = write_table(p.path("%s_torque_%s.dat" % (name, start)), ("step", "tau1", "tau2"),
                       (k, t1, t2))
    made.append(p.plot("trace", "%s_trace_%s" % (name, start), dat=tdat, tau=taud,
                       nsteps=str(n), dt="%g" % (tr["t"][1] - tr["t"][0] if n else 0.02),
                       ttl=paper_label("trace_" + start, case) + "Motion " + ttl))
    return made


# ---- configuration space -------------------------------------------------------------
def cspace(p, name, case, grid, ev, scn):
    t1, t2, lab, source = grid
    d = p.path("cspace.dat")
    colour = {0: (150, 150, 150), 1: (245, 183, 177), 2: (255, 255, 255)}
    with open(d, "w") as fh:
        fh.write("# theta1 theta2 r g b: blocked grey, trapped pink, reachable white (%s)\n"
                 % source)
        for i in range(len(t1)):
            for j in range(len(t2)):
                fh.write("%.5f %.5f %d %d %d\n" % ((t1[i], t2[j]) + colour[int(lab[i, j])]))
            fh.write("\n")
    files = {}
    counts = {}
    for o in OUTCOME_STYLE:
        sel = ev["outcome"] == o if ev is not None else np.zeros(0, dtype=bool)
        counts[o] = int(sel.sum())
        # an outcome nobody had gets a point outside the plot, so that its key entry shows
        files[o] = write_table(p.path("%s_eval_%s.dat" % (name, o)), ("theta1", "theta2", "start"),
                               (ev["theta1"][sel], ev["theta2"][sel], ev["start"][sel])
                               if counts[o] else ([-100.0], [-100.0], ["none"]))
    ikd = p.path("%s_ik.dat" % name)
    with open(ikd, "w") as fh:
        for k, (a, b) in enumerate(scn.ik, 1):
            fh.write("%.4f %.4f \"IK (%d)\"\n" % (a, b, k))
    motions = p.path("%s_motions.dat" % name)
    with open(motions, "w") as fh:
        if ev is not None:
            for i in np.nonzero(np.char.startswith(ev["start"], "motion"))[0]:
                fh.write("%.4f %.4f %s\n" % (ev["theta1"][i], ev["theta2"][i], ev["start"][i]))
    nfree = int((lab > 0).sum())
    sub = ("%.0f%% of the joint box free, %.0f%% of it trapped (%s)"
           % (100.0 * nfree / lab.size, 100.0 * (lab == 1).sum() / max(1, nfree), esc(source)))
    tot = sum(counts.values())
    return p.plot("cspace", "%s_cspace" % name, dat=d, ik=ikd, motions=motions,
                  succ=files["success"], coll=files["collision"], tout=files["timeout"],
                  nsucc="success (%d)" % counts["success"],
                  ncoll="collision (%d)" % counts["collision"],
                  ntout="timeout (%d)" % counts["timeout"],
                  ttl="Configuration space and evaluation outcomes, %s: %s (%d starts)"
                  % (esc(CASE_TITLE.get(case, case)), esc(name), tot), sub=sub)


# ---- table size ----------------------------------------------------------------------
def tablesize(p, csv):
    if not csv or not os.path.exists(csv):
        print("figures: no %s (the firmware table-size study): tablesize figure skipped" % csv)
        return None
    d = rlarm_io.read_tablesize(csv)
    fmts = sorted(set(d["format"].tolist()))
    files = []
    for f in fmts:
        sel = d["format"] == f
        order = np.argsort(d["flash_bytes"][sel])
        files.append(write_table(
            p.path("tablesize_%s.dat" % f), ("flash_bytes", "success_pct", "collision_pct",
                                            "size_cells"),
            (d["flash_bytes"][sel][order],
             100.0 * d["successes"][sel][order] / d["starts"][sel][order],
             100.0 * d["collisions"][sel][order] / d["starts"][sel][order],
             d["size_cells"][sel][order])))
    return p.plot("tablesize", "tablesize", files=" ".join(files),
                  names="|".join(esc(f) for f in fmts),
                  ttl="Evaluation success rate against table size in flash")


# ---- main ----------------------------------------------------------------------------
MAIN = (("learning_compare", "learning_compare"), ("{run}_learning", "learning"),
        ("{run}_V", "V"), ("{run}_mu", "mu"), ("{run}_sigma", "sigma"),
        ("{run}_workspace_motion1", "workspace_motion1"),
        ("{run}_workspace_motion2", "workspace_motion2"),
        ("{run}_trace_motion1", "trace_motion1"), ("{run}_trace_motion2", "trace_motion2"),
        ("{run}_cspace", "cspace"), ("tablesize", "tablesize"))


# The goal run's main figures (the first --goal run), for the README.
GOAL_MAIN = (("{run}_learning", "goal_learning"), ("{run}_goalmap", "goal_map"),
             ("{run}_goaltraj", "goal_traj"), ("{run}_goaljump", "goal_jump"))


def motions(p, run, name, case, scn, paper):
    """The figures of every trace_<start>.csv of the run."""
    made = []
    scene_gp = scene(p, scn)
    traces = sorted(f for f in os.listdir(run) if f.startswith("trace_") and f.endswith(".csv"))
    if not traces:
        print("figures: no trace_*.csv in %s: motion figures skipped" % run)
    for f in traces:
        start = f[len("trace_"):-len(".csv")]
        made += motion(p, run, name, case, start, rlarm_io.read_trace(os.path.join(run, f)),
                       scn, scene_gp, paper)
    return made


# ---- the goal-conditioned controller (build/rlarm-goal) ---------------------------------
# Destinations of the trajectory figure: between B and C (the D), the
# default D, and three around the workspace; all from the start motion2.
GOAL_DESTS = ((0.38, 0.20), (-0.193, 0.395), (-0.30, 0.10), (0.20, -0.30), (-0.05, 0.25))
GOAL_START = "motion2"
GOAL_JUMP = 25


def goal_eval(args, run, out, extra):
    """build/rlarm-goal eval of RUN's tables into folder out; its eval.csv."""
    os.makedirs(out, exist_ok=True)
    rlarm_io.run_rlarm(args.rlarm_goal, ["eval", "--tables", os.path.join(run, "tables.bin"),
                                         "--out", out] + extra
                       + (["--scenario", args.scenario] if args.scenario else []))
    return rlarm_io.read_eval(os.path.join(out, "eval.csv"))


def goal_map(p, name, ev, scn):
    """Success per grid destination over its reachable starts."""
    grid = np.char.startswith(ev["start"], "d") & (ev["label"] == "reachable")
    keys = sorted(set(zip(ev["dest_x"][grid].round(4), ev["dest_y"][grid].round(4))))
    xs, ys, rate, n = [], [], [], []
    for x, y in keys:
        m = grid & (ev["dest_x"].round(4) == x) & (ev["dest_y"].round(4) == y)
        xs.append(x)
        ys.append(y)
        n.append(int(m.sum()))
        rate.append(float((ev["outcome"][m] == "success").mean()))
    d = write_table(p.path("%s_goalmap.dat" % name), ("dest_x", "dest_y", "success", "starts"),
                    (xs, ys, rate, n))
    total = int(grid.sum())
    succ = int((ev["outcome"][grid] == "success").sum())
    return p.plot("goalmap", "%s_goalmap" % name, dat=d, scene=scene(p, scn, [], "scene_goal.gp"),
                  half="%g" % 0.02,
                  ttl="%s: greedy success per destination (0.04 m grid): %d of %d reachable "
                      "pairs, %.1f%%"
                      % (esc(name), succ, total, 100.0 * succ / max(total, 1)))


def goal_traj(p, run, name, scn, args):
    """Tip paths from one start to several destinations (eval --dest X,Y --trace)."""
    tips = p.path("%s_goaltraj_tips.dat" % name)
    dests = []
    with open(tips, "w") as fh:
        fh.write("# tip_x tip_y step: one block per destination (%s)\n"
                 % "; ".join("(%g, %g)" % d for d in GOAL_DESTS))
        for k, (x, y) in enumerate(GOAL_DESTS):
            out = p.path("%s_goal_dest%d" % (name, k))
            goal_eval(args, run, out, ["--dest", "%g,%g" % (x, y), "--trace", GOAL_START])
            tr = rlarm_io.read_trace(os.path.join(out, "trace_%s.csv" % GOAL_START))
            ev = rlarm_io.trace_outcome(tr)
            dests.append((x, y, "D%d: %s, %d steps" % (k + 1, ev, len(tr["step"]) - 1)))
            for i in range(len(tr["step"])):
                fh.write("%.5f %.5f %d\n" % (tr["tip_x"][i], tr["tip_y"][i], i))
            fh.write("\n\n")
    arm = p.path("%s_goaltraj_arm.dat" % name)
    with open(arm, "w") as fh:
        fh.write("0 0\n%.5f %.5f\n%.5f %.5f\n" % (tr["elbow_x"][0], tr["elbow_y"][0],
                                                 tr["tip_x"][0], tr["tip_y"][0]))
    return p.plot("goaltraj", "%s_goaltraj" % name, tips=tips, arm=arm, n=str(len(GOAL_DESTS)),
                  scene=scene(p, scn, dests, "scene_goaltraj.gp"),
                  ttl="%s: one table, %d destinations from the start %s (greedy, eval --dest)"
                      % (esc(name), len(GOAL_DESTS), GOAL_START))


def goal_jump(p, run, name, scn, args):
    """A moving destination: the first reachable pair of eval --jump whose arm reaches
    the final D, its D jumping at least 0.3 m, drawn as a workspace motion."""
    out = p.path("%s_goal_jump" % name)
    ev = goal_eval(args, run, out, ["--jump", str(GOAL_JUMP)])
    far = np.hypot(ev["dest_x"] - ev["first_x"], ev["dest_y"] - ev["first_y"]) >= 0.3
    ok = np.nonzero((ev["label"] == "reachable") & (ev["outcome"] == "success") & far)[0]
    if not ok.size:
        print("figures: no pair of eval --jump %d reached its final D: %s_goaljump skipped"
              % (GOAL_JUMP, name))
        return []
    i = int(ok[0])
    start = str(ev["start"][i])
    goal_eval(args, run, out, ["--jump", str(GOAL_JUMP), "--trace", start])
    tr = rlarm_io.read_trace(os.path.join(out, "trace_%s.csv" % start))
    dests = [(ev["first_x"][i], ev["first_y"][i], "D before step %d" % GOAL_JUMP),
             (ev["dest_x"][i], ev["dest_y"][i], "D from step %d" % GOAL_JUMP)]
    reached = sum(1 for k in range(len(ev["start"])) if ev["label"][k] == "reachable"
                  and ev["outcome"][k] == "success")
    ttl = ("%s, %s: the destination jumps at step %d; reached %d steps after the jump "
           "(of the reachable pairs: %d of %d reach the final D)"
           % (esc(name), start, GOAL_JUMP, len(tr["step"]) - 1 - GOAL_JUMP, reached,
              int((ev["label"] == "reachable").sum())))
    made = motion(p, run, name, "goal", start, tr, scn,
                  scene(p, scn, dests, "scene_goaljump.gp"), None)
    # motion() names its figures after the start: give the workspace one a stable name
    src = made[0]
    dst = os.path.join(p.out, "%s_goaljump.%s" % (name, p.fmt))
    shutil.copyfile(src, dst)
    p.made.append(dst)
    print("figures: %s -> %s (%s)" % (src, dst, ttl))
    return made + [dst]


def draw_goal(p, run, scn, args):
    name = os.path.basename(os.path.realpath(run).rstrip("/"))
    made = [learning(p, run, name, "goal", rlarm_io.read_log(os.path.join(run, "log.csv")), None)]
    ev_path = os.path.join(run, "eval.csv")
    if os.path.exists(ev_path):
        made.append(goal_map(p, name, rlarm_io.read_eval(ev_path), scn))
    else:
        print("figures: no %s (make train CASE=goal evaluates): %s_goalmap skipped"
              % (ev_path, name))
    made.append(goal_traj(p, run, name, scn, args))
    made += goal_jump(p, run, name, scn, args)
    return name, made


def draw_run(p, run, scn, grid, args):
    name = os.path.basename(os.path.realpath(run).rstrip("/"))
    case = run_case(run)[0]
    made = []
    log = rlarm_io.read_log(os.path.join(run, "log.csv"))
    paper = rlarm_io.summary(args.rlarm, run)["paper"]
    made.append(learning(p, run, name, case, log, paper))
    if case.endswith("-3link"):
        # three links (build/rlarm3): the learning curve and the traced motions in
        # the workspace; the surfaces and the map are two-dimensional
        return name, made + motions(p, run, name, case, scn, paper)
    tb = os.path.join(run, "tables.bin")
    if os.path.exists(tb):
        t = rlarm_tables.Tables.load(tb)
        print("figures: %s" % t.describe())
        made += surfaces(p, name, case, t, scn, grid)
    else:
        print("figures: no %s: surfaces skipped" % tb)
    ev_path = os.path.join(run, "eval.csv")
    ev = rlarm_io.read_eval(ev_path) if os.path.exists(ev_path) else None
    if ev is None:
        print("figures: no %s: evaluation starts not marked" % ev_path)
    made.append(cspace(p, name, case, grid, ev, scn))
    made += motions(p, run, name, case, scn, paper)
    return name, made


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--run", action="append", default=[], help="run folder (repeatable); "
                    "the first is the main one (README)")
    ap.add_argument("--compare", nargs="*", default=[], metavar="RUN",
                    help="runs for the Case 1 / Case 2 overlay")
    ap.add_argument("--tablesize", default="runs/tablesize/tablesize.csv")
    ap.add_argument("--out", default="runs/figures")
    ap.add_argument("--rlarm", default=rlarm_io.RLARM, help="the trainer, asked for the "
                    "scenario, the cspace and the summaries (default build/rlarm)")
    ap.add_argument("--scenario", default=None, help="scenario file the runs used")
    ap.add_argument("--goal", action="append", default=[], metavar="RUN",
                    help="a goal run (build/rlarm-goal, preset goal; repeatable)")
    ap.add_argument("--rlarm-goal", default=os.path.join(rlarm_io.ROOT, "build", "rlarm-goal"),
                    help="the goal trainer, for the goal runs' evaluations")
    ap.add_argument("--format", choices=("png", "svg"), default="png")
    ap.add_argument("--gnuplot", default="gnuplot")
    ap.add_argument("--copy-main", metavar="DIR", help="copy the main figures of the last "
                    "drawing into DIR, and draw nothing")
    args = ap.parse_args(argv)

    manifest = os.path.join(args.out, "main.txt")
    if args.copy_main:
        if not os.path.exists(manifest):
            raise SystemExit("figures: no %s: run make figures first" % manifest)
        os.makedirs(args.copy_main, exist_ok=True)
        with open(manifest) as fh:
            for line in fh:
                src, dst = line.split()
                shutil.copyfile(src, os.path.join(args.copy_main, dst))
                print("figures: %s -> %s" % (src, os.path.join(args.copy_main, dst)))
        return 0

    p = Plotter(args.out, args.format, args.gnuplot)
    try:
        scn = rlarm_io.scenario(args.rlarm, args.scenario)
        grid = rlarm_io.cspace(args.rlarm, args.scenario) + ("`rlarm cspace`",)
        names, seen = [], set()
        seen.update(os.path.realpath(run) for run in args.goal)
        for run in args.run:
            if not os.path.exists(os.path.join(run, "log.csv")):
                raise SystemExit("figures: %s has no log.csv (make train first)" % run)
            if rlarm_io.run_goal(run) and os.path.realpath(run) not in seen:
                args.goal.append(run)  # the last make train was CASE=goal
                seen.add(os.path.realpath(run))
            if os.path.realpath(run) not in seen:  # runs/last is also a named run
                seen.add(os.path.realpath(run))
                names.append(draw_run(p, run, scn, grid, args)[0])
        goal_names = [draw_goal(p, run, scn, args)[0] for run in args.goal]
        if args.compare:
            compare(p, args.compare)
        tablesize(p, args.tablesize)
    except (rlarm_io.FormatError, rlarm_tables.TablesError) as e:
        raise SystemExit("figures: %s" % e)
    if names or goal_names:
        with open(manifest, "w") as fh:
            for pattern, stable in MAIN if names else ():
                src = os.path.join(args.out, "%s.%s" % (pattern.format(run=names[0]), args.format))
                if src in p.made:
                    fh.write("%s %s.%s\n" % (src, stable, args.format))
            for pattern, stable in GOAL_MAIN if goal_names else ():
                src = os.path.join(args.out, "%s.%s" % (pattern.format(run=goal_names[0]),
                                                       args.format))
                if src in p.made:
                    fh.write("%s %s.%s\n" % (src, stable, args.format))
    print("figures: %d figures in %s" % (len(p.made), args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
