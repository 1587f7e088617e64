"""rlarm_io - readers for the trainer's text outputs (numpy and the stdlib only).

Every reader checks the header and the type of every field and raises
FormatError("FILE:LINE: ...") naming the column, so a changed format fails loudly.

    read_log(path)       OUT/log.csv, one row per training cycle
    read_eval(path)      OUT/eval.csv, one row per evaluation start (three links: theta3;
                         build/rlarm-goal: each pair's destination)
    read_trace(path)     OUT/trace_<start>.csv, one row per control step (two links,
                         or three: build/rlarm3 adds theta3, theta3dot, tau3, wrist_x/y)
    read_cspace(path)    the CSV of `rlarm cspace` (i1,i2,theta1,theta2,label)
    read_tablesize(path) runs/tablesize/tablesize.csv (firmware table-size study)

Numeric columns come back as numpy arrays (int64 or float64), text columns as
numpy arrays of str, all in a dict keyed by column name.

What the trainer knows (the scenario and the arm's geometry, the configuration
space, a run's summary) is asked of build/rlarm, never computed again here:

    scenario(rlarm, path)  `rlarm scenario`: fields, links, IK solutions (a Scenario)
    cspace(rlarm, path)    `rlarm cspace`: (theta1 centres, theta2 centres, label[i1, i2])
    summary(rlarm, run)    `rlarm summary --json`: the run's figures beside the paper's
"""

import csv
import json
import os
import subprocess

import numpy as np

LOG_COLUMNS = ("cycle", "successes", "collisions", "timeouts", "steps", "mean_return",
               "obstacle_hits", "limit_hits", "speed_penalties", "arrival_speed", "wall_s")
EVAL_COLUMNS = ("start", "theta1", "theta2", "label", "outcome", "steps", "arrival_speed",
                "torque_change")
TRACE_COLUMNS = ("step", "t", "theta1", "theta1dot", "theta2", "theta2dot", "tau1", "tau2",
                 "V", "elbow_x", "elbow_y", "tip_x", "tip_y", "event")
EVAL3_COLUMNS = EVAL_COLUMNS[:3] + ("theta3",) + EVAL_COLUMNS[3:]
# build/rlarm-goal's: each (start, D) pair's destination, and with a jump the first one
EVALG_COLUMNS = EVAL_COLUMNS[:3] + ("dest_x", "dest_y", "first_x", "first_y", "jump") + \
    EVAL_COLUMNS[3:]
TRACE3_COLUMNS = ("step", "t", "theta1", "theta1dot", "theta2", "theta2dot", "theta3",
                  "theta3dot", "tau1", "tau2", "tau3", "V", "elbow_x", "elbow_y", "wrist_x",
                  "wrist_y", "tip_x", "tip_y", "event")
CSPACE_COLUMNS = ("i1", "i2", "theta1", "theta2", "label")
TABLESIZE_COLUMNS = ("size_cells", "flash_bytes", "format", "successes", "collisions",
                     "timeouts", "starts")

EVAL_LABELS = ("reachable", "trapped")
OUTCOMES = ("success", "collision", "timeout")
EVENTS = ("none",) + OUTCOMES
CSPACE_BLOCKED, CSPACE_TRAPPED, CSPACE_REACHABLE = 0, 1, 2

# Column types: 'i' integer, 'f' float, 'f?' float or empty (NaN), 's' text.
_LOG_TYPES = dict(cycle="i", successes="i", collisions="i", timeouts="i", steps="i",
                  mean_return="f", obstacle_hits="i", limit_hits="i", speed_penalties="i",
                  arrival_speed="f?", wall_s="f")
_EVAL_TYPES = dict(start="s", theta1="f", theta2="f", label="s", outcome="s", steps="i",
                   arrival_speed="f?", torque_change="f")
_TRACE_TYPES = dict(step="i", t="f", theta1="f", theta1dot="f", theta2="f", theta2dot="f",
                    tau1="f", tau2="f", V="f", elbow_x="f", elbow_y="f", tip_x="f",
                    tip_y="f", event="s")
_EVAL3_TYPES = dict(_EVAL_TYPES, theta3="f")
_EVALG_TYPES = dict(_EVAL_TYPES, dest_x="f", dest_y="f", first_x="f", first_y="f", jump="i")
_TRACE3_TYPES = dict(_TRACE_TYPES, theta3="f", theta3dot="f", tau3="f", wrist_x="f",
                     wrist_y="f")
_CSPACE_TYPES = dict(i1="i", i2="i", theta1="f", theta2="f", label="i")
_TABLESIZE_TYPES = dict(size_cells="i", flash_bytes="i", format="s", successes="i",
                        collisions="i", timeouts="i", starts="i")


ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RLARM = os.environ.get("RLARM", os.path.join(ROOT, "build", "rlarm"))


class FormatError(ValueError):
    """A trainer output that does not have the documented format."""


def run_rlarm(rlarm, args):
    """The stdout of `rlarm ARGS`; FormatError naming the command when it fails."""
    rlarm = rlarm or RLARM
    cmd = [rlarm] + list(args)
    if not os.path.exists(rlarm):
        raise FormatError("%s: not built (make build/rlarm)" % rlarm)
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise FormatError("`%s` failed: %s" % (" ".join(cmd), r.stderr.strip() or "no output"))
    return r.stdout


class Scenario:
    """A scenario as `rlarm scenario` prints it: its fields as attributes (th_min,
    th_max, dest, tol, max_steps, obstacles [(label, (x0, y0, x1, y1))], links, ik,
    hash), and source, the file it came from."""

    def __init__(self, d, source):
        self.__dict__.update(d)
        self.dest = tuple(d["dest"])
        self.obstacles = [(chr(ord("A") + k), tuple(r)) for k, r in enumerate(d["obstacles"])]
        self.ik = [tuple(p) for p in d["ik"]]
        self.source = source


def scenario(rlarm=None, path=None):
    """The scenario of file path (None: the built-in one), read by the trainer."""
    out = run_rlarm(rlarm, ["scenario"] + (["--scenario", path] if path else []))
    return Scenario(json.loads(out), str(path) if path else "the built-in scenario")


def cspace(rlarm=None, path=None):
    """The configuration-space map of `rlarm cspace` as cspace_grid gives it."""
    out = run_rlarm(rlarm, ["cspace"] + (["--scenario", path] if path else []))
    return cspace_grid(read_cspace("rlarm cspace", lines=out.splitlines()))


def run_joints(run):
    """The joints of RUN's tables (tables.bin, else checkpoint.bin); 2 without either."""
    import rlarm_tables  # here: rlarm_tables needs nothing of this module
    for f in ("tables.bin", "checkpoint.bin"):
        path = os.path.join(run, f)
        if os.path.exists(path):
            return rlarm_tables.Tables.load(path).joints
    return 2


def run_goal(run):
    """1 when RUN is a goal run (build/rlarm-goal): its eval.csv has each pair's
    destination. Its tables have two more inputs, which rlarm_tables does not read."""
    try:
        with open(os.path.join(run, "eval.csv"), newline="") as fh:
            return fh.readline().strip() == ",".join(EVALG_COLUMNS)
    except OSError:
        return False


def summary(rlarm, run):
    """`rlarm summary --run RUN --json` as a dict (its keys: README, "Results"). A
    three-link run's files are build/rlarm3's: the rlarm3 beside rlarm reads them; a
    goal run's build/rlarm-goal's."""
    rlarm = rlarm or RLARM
    if run_goal(run):
        return json.loads(run_rlarm(rlarm + "-goal", ["summary", "--run", os.fspath(run),
                                                      "--json"]))
    if run_joints(run) == 3:
        rlarm += "3"
    return json.loads(run_rlarm(rlarm, ["summary", "--run", os.fspath(run), "--json"]))


def _convert(text, kind, where, col):
    text = text.strip()
    if kind == "s":
        return text
    if kind == "f?" and text == "":
        return float("nan")
    try:
        if kind == "i":
            return int(text)
        return float(text)
    except ValueError:
        want = "an integer" if kind == "i" else "a number"
        raise FormatError("%s: column %s: %r is not %s" % (where, col, text, want)) from None


def read_csv(path, columns, types, exact=True, lines=None):
    """Read a CSV file whose header holds `columns` (exactly, in order, when exact;
    otherwise as a subset in any order). `lines` replaces the file's text (an
    iterable of lines), for output captured from a program. Returns a dict of
    numpy arrays, one per column."""
    name = os.fspath(path)
    if lines is None:
        try:
            fh = open(name, newline="")
        except OSError as e:
            raise FormatError("%s: cannot open: %s" % (name, e.strerror)) from None
        with fh:
            rows = list(csv.reader(fh))
    else:
        rows = list(csv.reader(lines))
    if not rows:
        raise FormatError("%s: empty file (expected the header %s)" % (name, ",".join(columns)))
    header = [h.strip() for h in rows[0]]
    if exact and tuple(header) != tuple(columns):
        raise FormatError("%s:1: header is %s, expected exactly %s"
                          % (name, ",".join(header), ",".join(columns)))
    missing = [c for c in columns if c not in header]
    if missing:
        raise FormatError("%s:1: header lacks column(s) %s" % (name, ",".join(missing)))
    index = {c: header.index(c) for c in columns}
    data = {c: [] for c in columns}
    for n, row in enumerate(rows[1:], start=2):
        if not row or (len(row) == 1 and not row[0].strip()):
            continue
        if len(row) != len(header):
            raise FormatError("%s:%d: %d fields, the header has %d"
                              % (name, n, len(row), len(header)))
        where = "%s:%d" % (name, n)
        for c in columns:
            data[c].append(_convert(row[index[c]], types[c], where, c))
    out = {}
    for c in columns:
        kind = types[c]
        if kind == "i":
            out[c] = np.array(data[c], dtype=np.int64)
        elif kind == "s":
            out[c] = np.array(data[c], dtype=str)
        else:
            out[c] = np.array(data[c], dtype=np.float64)
    return out


def _check_values(name, d, col, allowed):
    bad = sorted(set(d[col].tolist()) - set(allowed))
    if bad:
        raise FormatError("%s: column %s has %s; allowed: %s"
                          % (name, col, ",".join(bad), ",".join(allowed)))


def _two_or_three(name, two, three):
    """The (columns, types) of a two-link file, or of a three-link one (build/rlarm3)
    when the file's header is exactly that."""
    try:
        with open(name, newline="") as fh:
            header = fh.readline().strip()
    except OSError:
        return two  # read_csv reports it
    return three if header == ",".join(three[0]) else two


def read_log(path):
    """The cycle log. Checks that cycles run 1, 2, 3, ... and that collisions =
    obstacle_hits + limit_hits, as the trainer documents."""
    d = read_csv(path, LOG_COLUMNS, _LOG_TYPES)
    name = os.fspath(path)
    n = len(d["cycle"])
    if n == 0:
        raise FormatError("%s: no cycles" % name)
    if not np.array_equal(d["cycle"], np.arange(1, n + 1)):
        k = int(np.argmax(d["cycle"] != np.arange(1, n + 1)))
        raise FormatError("%s:%d: cycle %d, expected %d (cycles are 1, 2, 3, ...)"
                          % (name, k + 2, d["cycle"][k], k + 1))
    bad = np.nonzero(d["collisions"] != d["obstacle_hits"] + d["limit_hits"])[0]
    if bad.size:
        raise FormatError("%s:%d: collisions != obstacle_hits + limit_hits" % (name, bad[0] + 2))
    return d


def read_eval(path):
    """The evaluation: one row per start."""
    name = os.fspath(path)
    cols = _two_or_three(name, (EVAL_COLUMNS, _EVAL_TYPES), (EVAL3_COLUMNS, _EVAL3_TYPES))
    cols = _two_or_three(name, cols, (EVALG_COLUMNS, _EVALG_TYPES))
    d = read_csv(path, *cols)
    _check_values(name, d, "label", EVAL_LABELS)
    _check_values(name, d, "outcome", OUTCOMES)
    return d


def read_trace(path):
    """One traced motion: row k is the state after k control steps."""
    name = os.fspath(path)
    d = read_csv(path, *_two_or_three(name, (TRACE_COLUMNS, _TRACE_TYPES),
                                      (TRACE3_COLUMNS, _TRACE3_TYPES)))
    n = len(d["step"])
    if n == 0:
        raise FormatError("%s: no rows" % name)
    if not np.array_equal(d["step"], np.arange(n)):
        raise FormatError("%s: steps are not 0, 1, 2, ..." % name)
    _check_values(name, d, "event", EVENTS)
    return d


def trace_outcome(trace):
    """The event of a trace's last row: none, success, collision or timeout."""
    return str(trace["event"][-1])


def read_cspace(path, lines=None):
    """The configuration-space grid; labels 0 blocked, 1 trapped, 2 reachable."""
    d = read_csv(path, CSPACE_COLUMNS, _CSPACE_TYPES, lines=lines)
    bad = ~np.isin(d["label"], (CSPACE_BLOCKED, CSPACE_TRAPPED, CSPACE_REACHABLE))
    if bad.any():
        raise FormatError("%s: label %d is not 0, 1 or 2"
                          % (os.fspath(path), d["label"][np.argmax(bad)]))
    return d


def cspace_grid(d):
    """The cspace rows as (theta1 centres, theta2 centres, label[i1, i2])."""
    n1 = int(d["i1"].max()) + 1
    n2 = int(d["i2"].max()) + 1
    if len(d["i1"]) != n1 * n2:
        raise FormatError("cspace: %d rows, expected %d x %d" % (len(d["i1"]), n1, n2))
    lab = np.full((n1, n2), -1, dtype=np.int64)
    lab[d["i1"], d["i2"]] = d["label"]
    if (lab < 0).any():
        raise FormatError("cspace: some grid cells are missing")
    t1 = np.zeros(n1)
    t2 = np.zeros(n2)
    t1[d["i1"]] = d["theta1"]
    t2[d["i2"]] = d["theta2"]
    return t1, t2, lab


def read_tablesize(path):
    """The firmware table-size study."""
    d = read_csv(path, TABLESIZE_COLUMNS, _TABLESIZE_TYPES, exact=False)
    if (d["starts"] <= 0).any():
        raise FormatError("%s: starts must be > 0" % os.fspath(path))
    return d
