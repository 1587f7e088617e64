#!/usr/bin/env python3
"""pin_check.py - the numbers of training, pinned.

Trains each configuration of tests/pinned.txt with build/rlarm (10 short cycles)
and compares the CRC-32 of its tables.bin (of the bytes before the file's own
CRC trailer: the CRC of a whole file that ends in its CRC is a constant), and of
its log.csv without the wall_s column, with the pinned values. A change that alters any number of a trained run
fails here, so it has to say so: update tests/pinned.txt in the same commit
(python3 tests/pin_check.py --update) and state why in the commit message.
"""
import argparse
import os
import subprocess
import sys
import tempfile
import zlib

PINS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "pinned.txt")


def log_crc(path):
    """CRC-32 of log.csv with the wall_s column removed (it is the only clock)."""
    with open(path, encoding="ascii") as f:
        rows = [line.rstrip("\n").split(",") for line in f]
    col = rows[0].index("wall_s")
    text = "".join(",".join(r[:col] + r[col + 1:]) + "\n" for r in rows)
    return zlib.crc32(text.encode("ascii"))


def run(rlarm, args, out):
    cmd = [rlarm, "train"] + args.split() + ["--out", out, "--force"]
    res = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if res.returncode != 0:
        sys.exit(f"pin_check: {' '.join(cmd)} failed ({res.returncode}): {res.stderr.strip()}")
    with open(os.path.join(out, "tables.bin"), "rb") as f:
        tables = zlib.crc32(f.read()[:-4])
    return tables, log_crc(os.path.join(out, "log.csv"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rlarm", default="build/rlarm")
    ap.add_argument("--update", action="store_true", help="rewrite pinned.txt from this build")
    a = ap.parse_args()
    pins = []
    with open(PINS, encoding="ascii") as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                name, args, tcrc, lcrc = line.rstrip("\n").split("|")
                pins.append((name.strip(), args.strip(), int(tcrc, 16), int(lcrc, 16)))
    bad = 0
    got = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, args, tcrc, lcrc in pins:
            t, l = run(a.rlarm, args, os.path.join(tmp, name))
            got.append((name, args, t, l))
            ok = (t, l) == (tcrc, lcrc)
            bad += not ok
            print(f"pin_check: {name:8s} tables {t:08x} log {l:08x} "
                  f"{'as pinned' if ok else f'PINNED tables {tcrc:08x} log {lcrc:08x}'}")
    if a.update:
        with open(PINS, encoding="ascii") as f:
            head = [line for line in f if line.startswith("#")]
        with open(PINS, "w", encoding="ascii") as f:
            f.writelines(head)
            for name, args, t, l in got:
                f.write(f"{name} | {args} | {t:08x} | {l:08x}\n")
        print(f"pin_check: {PINS} updated")
        return 0
    if bad:
        print(f"pin_check: {bad} of {len(pins)} configurations changed their numbers "
              "(see the top of tests/pin_check.py)")
        return 1
    print(f"pin_check: all {len(pins)} configurations as pinned")
    return 0


if __name__ == "__main__":
    sys.exit(main())
