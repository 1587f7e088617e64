#!/usr/bin/env python3
"""tablesize - one row of the goal preset's table-size study (make tablesize CASE=goal).

    tablesize.py --eval DIR/eval.csv --size CELLS --goal-q Q --format f32|i16|i8
    tablesize.py --header        the CSV header line

Reads the greedy evaluation `build/rlarm-goal eval` wrote for one table (float, or
dequantized by tools/rlarm_export.py --dequantized) and prints one CSV row:
    size_cells, goal_q (elements per goal input, as trained), flash_bytes (the J mu
    tables: cells x J x 4, 2 or 1 bytes), format, the goal set's random (start, D) pairs: reachable, successes among them,
    success % of reachable; the destination grid's pairs: the same three.
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rlarm_io import FormatError, read_eval  # noqa: E402

BYTES = {"f32": 4, "i16": 2, "i8": 1}
JOINTS = 2
HEADER = ("size_cells,goal_q,flash_bytes,format,pairs_reachable,pairs_success,pairs_success_pct,"
          "grid_reachable,grid_success,grid_success_pct")


def tally(d, prefix):
    """(reachable, successes) over the rows whose start name begins with prefix."""
    n = s = 0
    for name, label, outcome in zip(d["start"], d["label"], d["outcome"]):
        if name.startswith(prefix) and label == "reachable":
            n += 1
            s += outcome == "success"
    return n, s


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--eval", help="eval.csv of build/rlarm-goal eval")
    ap.add_argument("--size", type=int, help="cells per table")
    ap.add_argument("--format", choices=sorted(BYTES))
    ap.add_argument("--goal-q", type=int, help="elements per goal input, as trained (the row's label)")
    ap.add_argument("--header", action="store_true", help="print the header line alone")
    a = ap.parse_args(argv)
    if a.header:
        print(HEADER)
        return
    if a.eval is None or a.size is None or a.format is None or a.goal_q is None:
        ap.error("--eval, --size, --format and --goal-q are needed (or --header)")
    try:
        d = read_eval(a.eval)
    except (OSError, FormatError) as e:
        raise SystemExit("tablesize: %s" % e)
    if a.size < 1:
        raise SystemExit("tablesize: --size %d: must be >= 1" % a.size)
    pn, ps = tally(d, "pair")
    gn, gs = tally(d, "d")
    if pn == 0:
        raise SystemExit("tablesize: %s has no reachable goal pairs (pairNNNN): not a goal "
                         "evaluation" % a.eval)
    print("%d,%d,%d,%s,%d,%d,%.2f,%d,%d,%.2f" % (
        a.size, a.goal_q, a.size * JOINTS * BYTES[a.format], a.format, pn, ps, 100.0 * ps / pn, gn, gs,
        100.0 * gs / gn if gn else 0.0))


if __name__ == "__main__":
    main()
