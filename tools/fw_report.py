#!/usr/bin/env python3
"""fw_report - sizes, stack bound and instruction counts of a firmware image.

    fw_report.py size   DIR           flash / RAM of DIR/rlarm_fw.elf, tables apart
    fw_report.py stack  DIR FUNC      worst-case stack of FUNC from the .ci call graphs
    fw_report.py budget DIR           flash, RAM and stack of DIR/rlarm_fw.elf against the targets
    fw_report.py bench  ELF --machine M [--target N --aim A]
                                      instructions per ctrl_step of a bench image under qemu

Stack: every object was compiled with -fstack-usage -fcallgraph-info=su, so each
.ci file lists its functions' frames ("N bytes (static)") and their calls; the
bound is the deepest path from FUNC (there is no recursion in the controller; an
indirect or unknown callee is an error).

Instructions: qemu-system-arm runs the bench image (tests/fw/bench_main.c: n steps
at pseudo-random states inside the accepted box, then exit) with -singlestep (one
guest instruction per translation block) and -d exec,nochain (one log line per
block executed); every logged PC between entering bench_begin and entering
bench_end, except those of the calling loop (bench) and of bench_begin itself, is
one executed instruction of the step: ctrl_step, its return included, and all it
calls, library code (the Cortex-M0's soft float) too.
"""

import argparse
import os
import re
import subprocess
import sys
import tempfile

ARM = "arm-none-eabi-"
# Targets of the PIL images: flash of the int16 Case 2 controller, RAM with stack
# without learning (the step's instruction targets are bench's --target).
TARGET_FLASH_I16 = 96 * 1024
TARGET_RAM = 2 * 1024


def sections(elf):
    out = subprocess.run([ARM + "size", "-A", elf], check=True, capture_output=True, text=True).stdout
    s = {}
    for line in out.splitlines():
        p = line.split()
        if len(p) >= 3 and p[0].startswith("."):
            s[p[0]] = int(p[1])
    return s


def symbols(elf):
    out = subprocess.run([ARM + "nm", "-S", "--size-sort", elf], check=True, capture_output=True,
                         text=True).stdout
    syms = {}
    for line in out.splitlines():
        p = line.split()
        if len(p) == 4:
            syms[p[3]] = (int(p[0], 16), int(p[1], 16), p[2])
    return syms


def sizes(d):
    elf = os.path.join(d, "rlarm_fw.elf")
    s = sections(elf)
    syms = symbols(elf)
    flash = s.get(".text", 0) + s.get(".ARM.exidx", 0) + s.get(".data", 0)
    ram = s.get(".data", 0) + s.get(".bss", 0) + s.get(".stack", 0)
    tables = sum(v[1] for k, v in syms.items() if k.startswith("rlarm_tables_") and k != "rlarm_tables")
    ctrl = syms.get("ctrl", (0, 0, ""))[1]
    return dict(flash=flash, ram=ram, tables=tables, code=flash - tables, ctrl=ctrl,
                stack=s.get(".stack", 0), bss=s.get(".bss", 0), data=s.get(".data", 0))


def cmd_size(a):
    z = sizes(a.dir)
    print("flash %d bytes (%.1f KB): tables %d, code and constants %d" %
          (z["flash"], z["flash"] / 1024, z["tables"], z["code"]))
    print("RAM   %d bytes: .data %d, .bss %d (controller instance %d), reserved stack %d" %
          (z["ram"], z["data"], z["bss"], z["ctrl"], z["stack"]))


def callgraph(d):
    frames, edges = {}, {}
    node = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
    edge = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
    for root, _, files in os.walk(os.path.join(d, "obj")):
        for f in files:
            if not f.endswith(".ci"):
                continue
            for line in open(os.path.join(root, f)):
                m = node.search(line)
                if m:
                    name, label = m.group(1), m.group(2)
                    fm = re.search(r"(\d+) bytes \((static|dynamic[^)]*)\)", label)
                    if fm:
                        if fm.group(2) != "static":
                            raise SystemExit("fw_report: %s has a %s stack frame" % (name, fm.group(2)))
                        frames[name] = int(fm.group(1))
                    else:
                        frames.setdefault(name, None)  # external: no frame known
                    continue
                m = edge.search(line)
                if m:
                    edges.setdefault(m.group(1), set()).add(m.group(2))
    return frames, edges


EXTERNAL = set()


def worst_stack(frames, edges, fn, path=()):
    if fn in path:
        raise SystemExit("fw_report: recursion through %s" % " -> ".join(path + (fn,)))
    if frames.get(fn) is None:
        if not path:
            raise SystemExit("fw_report: no stack frame known for %s" % fn)
        # a library function compiled elsewhere (libm, libgcc): named in the report
        EXTERNAL.add(fn)
        return 0, (fn + "(library)",)
    best, best_path = 0, ()
    for callee in sorted(edges.get(fn, ())):
        s, p = worst_stack(frames, edges, callee, path + (fn,))
        if s > best:
            best, best_path = s, p
    return frames[fn] + best, (fn,) + best_path


def cmd_stack(a):
    frames, edges = callgraph(a.dir)
    s, p = worst_stack(frames, edges, a.func)
    print("stack of %s: %d bytes worst case (%s)%s" % (a.func, s, " -> ".join(
        "%s %d" % (f, frames[f]) if f in frames else f for f in p),
        "; plus the frames of library functions %s" % ", ".join(sorted(EXTERNAL)) if EXTERNAL else ""))
    return s


def cmd_budget(a):
    """Flash, RAM and stack of the PIL image in DIR against the targets."""
    z = sizes(a.dir)
    frames, edges = callgraph(a.dir)
    stack, _ = worst_stack(frames, edges, "ctrl_step")
    print("%s: flash %d bytes (%.1f KB; tables %d), RAM %d bytes (.data %d + .bss %d + stack %d), "
          "ctrl_step stack %d bytes, instance %d bytes" %
          (a.format, z["flash"], z["flash"] / 1024, z["tables"], z["ram"], z["data"], z["bss"],
           z["stack"], stack, z["ctrl"]))
    bad = []
    if a.format == "i16" and z["flash"] > TARGET_FLASH_I16:
        bad.append("flash %d > %d" % (z["flash"], TARGET_FLASH_I16))
    if z["ram"] > TARGET_RAM:
        bad.append("RAM %d > %d" % (z["ram"], TARGET_RAM))
    for b in bad:
        print("%s: TARGET MISSED: %s" % (a.format, b))
    return 1 if bad else 0


def step_counts(elf, qemu, machine, steps):
    """Instructions of each ctrl_step call of the bench image ELF under qemu."""
    syms = symbols(elf)
    begin = syms["bench_begin"][0] & ~1
    end = syms["bench_end"][0] & ~1
    # the caller's glue and the opening marker's return are not the step's
    glue = [((v[0] & ~1), (v[0] & ~1) + v[1]) for k, v in syms.items() if k in ("bench", "bench_begin")]
    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, "exec.log")
        cmd = [qemu, "-M", machine, "-display", "none", "-monitor", "none", "-serial", "null",
               "-semihosting-config", "enable=on,target=native", "-singlestep",
               "-d", "exec,nochain", "-D", log, "-kernel", elf]
        r = subprocess.run(cmd, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=600)
        if r.returncode != 0:
            raise SystemExit("fw_report: %s on %s failed (%d; 1 = ctrl_init refused the tables or "
                             "a step faulted): %s" % (elf, machine, r.returncode, r.stderr[-500:]))
        pcre = re.compile(r"Trace \d+: 0x[0-9a-f]+ \[[0-9a-f]+/([0-9a-f]+)/")
        counts, inside, n = [], False, 0
        with open(log) as fh:
            for line in fh:
                m = pcre.search(line)
                if not m:
                    continue
                pc = int(m.group(1), 16)
                if pc == begin:
                    inside, n = True, 0
                elif pc == end and inside:
                    counts.append(n)
                    inside = False
                elif inside and not any(lo <= pc < hi for lo, hi in glue):
                    n += 1
    if len(counts) != steps:
        raise SystemExit("fw_report: counted %d steps, expected %d" % (len(counts), steps))
    return counts


def cmd_bench(a):
    insns = step_counts(a.elf, a.qemu, a.machine, a.steps)
    z = sections(a.elf)
    flash = z.get(".text", 0) + z.get(".ARM.exidx", 0) + z.get(".data", 0)
    mean = sum(insns) / len(insns)
    goal = ""
    if a.target:
        goal = " (target <= %d, aim %d)" % (a.target, a.aim) if a.aim else " (target <= %d)" % a.target
    print("%-22s ctrl_step instructions over %d steps: min %d mean %.1f max %d%s%s; image flash %d bytes"
          % (a.label + ":", len(insns), min(insns), mean, max(insns),
             "" if min(insns) == max(insns) else " (NOT constant)", goal, flash))
    if a.target and max(insns) > a.target:
        print("%s: TARGET MISSED: instructions %d > %d" % (a.label, max(insns), a.target))
        return 1
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("size")
    p.add_argument("dir")
    p = sub.add_parser("stack")
    p.add_argument("dir")
    p.add_argument("func")
    p = sub.add_parser("budget")
    p.add_argument("dir")
    p.add_argument("--format", default="f32")
    p = sub.add_parser("bench")
    p.add_argument("elf")
    p.add_argument("--qemu", default="qemu-system-arm")
    p.add_argument("--machine", default="mps2-an386")
    p.add_argument("--steps", type=int, default=200)
    p.add_argument("--label", default="ctrl_step")
    p.add_argument("--target", type=int, default=0, help="most instructions allowed (0: none)")
    p.add_argument("--aim", type=int, default=0)
    a = ap.parse_args()
    if a.cmd == "size":
        cmd_size(a)
    elif a.cmd == "stack":
        cmd_stack(a)
    elif a.cmd == "budget":
        sys.exit(cmd_budget(a))
    else:
        sys.exit(cmd_bench(a))


if __name__ == "__main__":
    main()
