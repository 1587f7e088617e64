#!/usr/bin/env python3
"""fw_report - sizes, stack bound and instruction counts of a firmware image.

    fw_report.py size  DIR            flash / RAM of DIR/rlarm_fw.elf, tables apart
    fw_report.py stack DIR FUNC       worst-case stack of FUNC from the .ci call graphs
    fw_report.py bench DIR --qemu Q [--machine M]
                                      instructions per ctrl_step under qemu -M M
                                      (mps2-an386, netduinoplus2, virt); on
                                      netduinoplus2 also the estimated STM32F405
                                      cycles, on virt also minstret

Stack: every object was compiled with -fstack-usage -fcallgraph-info=su, so each
.ci file lists its functions' frames ("N bytes (static)") and their calls; the
bound is the deepest path from FUNC (there is no recursion in the controller; an
indirect or unknown callee is an error).

Instructions: qemu-system-arm runs the image with -singlestep (one guest
instruction per translation block) and -d exec,nochain (one log line per block
executed), the host sends "B n" (n steps at pseudo-random states inside the
accepted box); every logged PC between entering bench_begin and entering
bench_end that lies in ctrl_step or a function it calls (the .ci call graph) is
one executed instruction of the step, its return included.

Cycles on the STM32F405 at 168 MHz (netduinoplus2 images): an ESTIMATE, because
qemu is not cycle-accurate and does not model the DWT (CYCCNT reads 0 there).
The traced instructions of the longest step are costed with the Cortex-M4
Technical Reference Manual's cycle counts (r0p1, 3.3.1; FPU 7.2.3): data
processing, MUL, IT 1; LDR, STR, VLDR, VSTR 2; LDRD, STRD 3; LDM, STM, PUSH,
POP, VPUSH, VPOP 1 + N registers; MLA, VMLA 3 (MLA 2); SDIV, UDIV 12 (worst);
VDIV, VSQRT 14; a taken branch 1 + P, P the pipeline refill (1 to 3 cycles).
Flash at 5 wait states (RM0090 table 10, 150 < HCLK <= 168 MHz) adds 5 cycles to
each flash read that misses the ART accelerator. The low estimate: P = 1, code
and literal pools in the ART caches, every table read (K per joint, random
cells) a miss. The high one: P = 3, every literal load and every 16-byte code
line of the step a miss as well (a cold cache, as after the main loop has run
other code between two ticks).
"""

import argparse
import os
import re
import subprocess
import sys
import tempfile

ARM = "arm-none-eabi-"
RV = "riscv64-unknown-elf-"
# qemu machine -> (qemu options, tools prefix)
MACHINES = {"mps2-an386": (["-M", "mps2-an386"], ARM),
            "netduinoplus2": (["-M", "netduinoplus2"], ARM),
            "virt": (["-M", "virt", "-bios", "none", "-icount", "shift=0"], RV)}
F405_HZ = 168e6
F405_WS = 5
# Targets of the issue: greedy step instructions with float tables, flash of the
# int16 Case 2 controller, RAM with stack without learning.
TARGET_INSNS = 250
TARGET_FLASH_I16 = 96 * 1024
TARGET_RAM = 2 * 1024


def prefix(elf):
    """The tools prefix for elf: Arm, or RISC-V (ELF e_machine 243)."""
    with open(elf, "rb") as fh:
        head = fh.read(20)
    return RV if int.from_bytes(head[18:20], "little") == 243 else ARM


def sections(elf):
    out = subprocess.run([prefix(elf) + "size", "-A", elf], check=True, capture_output=True, text=True).stdout
    s = {}
    for line in out.splitlines():
        p = line.split()
        if len(p) >= 3 and p[0].startswith("."):
            s[p[0]] = int(p[1])
    return s


def symbols(elf):
    out = subprocess.run([prefix(elf) + "nm", "-S", "--size-sort", elf], check=True, capture_output=True,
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


def run_bench(a, elf, log):
    """Run elf under qemu with the exec trace in log, send "B n" once the banner
    is out (a UART drops what comes before it is enabled); the BENCH reply."""
    opts, _ = MACHINES[a.machine]
    cmd = [a.qemu] + opts + ["-display", "none", "-monitor", "none", "-serial", "stdio",
                             "-semihosting-config", "enable=on,target=native", "-singlestep",
                             "-d", "exec,nochain", "-D", log, "-kernel", elf]
    p = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    banner = p.stdout.readline()
    if not banner.startswith("RLARM-PIL"):
        p.kill()
        raise SystemExit("fw_report: no banner from %s: %r" % (elf, banner))
    p.stdin.write("B %x\nQ\n" % a.steps)
    p.stdin.flush()
    reply = p.stdout.readline().split()
    out, err = p.communicate(timeout=600)
    if p.returncode != 0 or reply[:1] != ["BENCH"]:
        raise SystemExit("fw_report: qemu failed (%d): %s %s %s" % (p.returncode, reply, out, err))
    return [int(v, 16) for v in reply[1:]]


def disassembly(elf):
    """pc -> (size in bytes, mnemonic, operands) of every instruction of elf."""
    out = subprocess.run([prefix(elf) + "objdump", "-d", elf], check=True, capture_output=True,
                         text=True).stdout
    insn = {}
    line_re = re.compile(r"^\s*([0-9a-f]+):\t((?:[0-9a-f]{4} ?)+)\s*\t(\S+)\s*(.*)$")
    for line in out.splitlines():
        m = line_re.match(line)
        if m:
            size = 2 * len(m.group(2).split())
            insn[int(m.group(1), 16)] = (size, m.group(3), m.group(4))
    return insn


def m4_cycles(op, args, taken, refill):
    """Cortex-M4 cycles of one instruction (module docstring), its flash wait
    states apart; taken: a branch that changed the flow."""
    op = op.split(".")[0]
    nregs = args.count(",") + 1 if "{" in args else 0
    if "{" in args:
        nregs = len(args[args.index("{") + 1:args.index("}")].split(","))
    if op in ("push", "pop", "ldmia", "stmia", "ldm", "stm", "stmdb", "ldmdb", "vpush", "vpop",
              "vldmia", "vstmia", "vldmdb", "vstmdb"):
        return 1 + nregs + (refill if "pc" in args and op.startswith(("pop", "ldm")) else 0)
    if op in ("ldrd", "strd"):
        return 3
    if op.startswith(("ldr", "str", "vldr", "vstr")):
        return 2 + (refill if op.startswith("ldr") and args.startswith("pc") else 0)
    if op in ("sdiv", "udiv"):
        return 12
    if op in ("vdiv", "vsqrt") or op.startswith(("vdiv", "vsqrt")):
        return 14
    if op in ("mla", "mls"):
        return 2
    if op.startswith(("vmla", "vmls", "vfma", "vfms", "vnmla", "vnmls")):
        return 3
    if op.startswith(("b", "cb")) and not op.startswith(("bic", "bfi", "bfc")):
        return 1 + (refill if taken else 0)
    return 1


def estimate_f405(trace, insn, table_reads):
    """(low, high) estimated STM32F405 cycles of one traced step: see the module
    docstring."""
    est = []
    for refill, cold in ((1, False), (3, True)):
        cyc, lits, lines = 0, 0, set()
        for i, pc in enumerate(trace):
            size, op, args = insn[pc]
            nxt = trace[i + 1] if i + 1 < len(trace) else None
            taken = nxt is not None and nxt != pc + size
            cyc += m4_cycles(op, args, taken, refill)
            lits += "[pc" in args.replace(" ", "")
            lines.add(pc // 16)
        cyc += F405_WS * table_reads
        if cold:
            cyc += F405_WS * (lits + len(lines))
        est.append(cyc)
    return est[0], est[1]


def cmd_bench(a):
    d = a.dir
    elf = os.path.join(d, "rlarm_fw.elf")
    syms = symbols(elf)
    begin = syms["bench_begin"][0] & ~1
    end = syms["bench_end"][0] & ~1
    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, "exec.log")
        reply = run_bench(a, elf, log)
        pcre = re.compile(r"Trace \d+: 0x[0-9a-f]+ \[[0-9a-f]+/([0-9a-f]+)/")
        # Only PCs inside the step's own call tree count (not the bench loop's glue).
        frames, edges = callgraph(d)
        tree, todo = set(), ["ctrl_step"]
        while todo:
            f = todo.pop()
            if f not in tree:
                tree.add(f)
                todo.extend(edges.get(f, ()))
        ranges = [(v[0] & ~1, (v[0] & ~1) + v[1]) for k, v in syms.items() if k in tree]
        traces, inside, cur = [], False, []
        with open(log) as fh:
            for line in fh:
                m = pcre.search(line)
                if not m:
                    continue
                pc = int(m.group(1), 16)
                if pc == begin:
                    inside, cur = True, []
                elif pc == end and inside:
                    traces.append(cur)
                    inside = False
                elif inside and any(lo <= pc < hi for lo, hi in ranges):
                    cur.append(pc)
    if len(traces) != a.steps:
        raise SystemExit("fw_report: counted %d steps, expected %d" % (len(traces), a.steps))
    insns = [len(t) for t in traces]
    z = sizes(d)
    frames, edges = callgraph(d)
    stack, _ = worst_stack(frames, edges, "ctrl_step")
    mean = sum(insns) / len(insns)
    ok_insn = max(insns) <= TARGET_INSNS
    print("%s: ctrl_step instructions over %d steps: min %d mean %.1f max %d (target <= %d%s)" %
          (a.format, len(insns), min(insns), mean, max(insns), TARGET_INSNS,
           "" if a.format == "f32" else ", float tables only"))
    print("%s: flash %d bytes (%.1f KB; tables %d), RAM %d bytes (.data %d + .bss %d + stack %d), "
          "ctrl_step stack %d bytes, instance %d bytes" %
          (a.format, z["flash"], z["flash"] / 1024, z["tables"], z["ram"], z["data"], z["bss"],
           z["stack"], stack, z["ctrl"]))
    cmin, cmax = reply[2], reply[3]
    if a.machine == "virt":
        print("%s: minstret around each step (with the counter reads and the bench_begin/"
              "bench_end calls): min %d max %d" % (a.format, cmin, cmax))
    else:
        print("%s: DWT CYCCNT around each step: min %d max %d (qemu does not model the DWT)"
              % (a.format, cmin, cmax))
    if a.machine == "netduinoplus2":
        insn = disassembly(elf)
        k = int(re.search(r"#define RLARM_TABLES_K (\d+)u",
                          open(os.path.join(a.header, "rlarm_tables_gen.h")).read()).group(1))
        longest = max(traces, key=len)
        lo, hi = estimate_f405(longest, insn, 2 * k)
        print("%s: STM32F405 at 168 MHz, 5 flash wait states: ESTIMATED %d..%d cycles per step "
              "(%.2f..%.2f us), from the traced instructions and the Cortex-M4 cycle table, "
              "not measured" % (a.format, lo, hi, 1e6 * lo / F405_HZ, 1e6 * hi / F405_HZ))
    bad = []
    if a.format == "f32" and not ok_insn:
        bad.append("instructions %d > %d" % (max(insns), TARGET_INSNS))
    if a.format == "i16" and z["flash"] > TARGET_FLASH_I16:
        bad.append("flash %d > %d" % (z["flash"], TARGET_FLASH_I16))
    if z["ram"] > TARGET_RAM:
        bad.append("RAM %d > %d" % (z["ram"], TARGET_RAM))
    for b in bad:
        print("%s: %s: %s" % (a.format, "not a target here" if a.report_only else "TARGET MISSED", b))
    return 1 if bad and not a.report_only else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("size")
    p.add_argument("dir")
    p = sub.add_parser("stack")
    p.add_argument("dir")
    p.add_argument("func")
    p = sub.add_parser("bench")
    p.add_argument("dir")
    p.add_argument("--qemu", default="qemu-system-arm")
    p.add_argument("--steps", type=int, default=200)
    p.add_argument("--format", default="f32")
    p.add_argument("--machine", default="mps2-an386", choices=sorted(MACHINES))
    p.add_argument("--header", help="the directory of the image's rlarm_tables_gen.h "
                   "(default: DIR)")
    p.add_argument("--report-only", action="store_true",
                   help="measure only: the targets are the two-link Case 2 image's")
    a = ap.parse_args()
    if a.cmd == "bench" and not a.header:
        a.header = a.dir
    if a.cmd == "size":
        cmd_size(a)
    elif a.cmd == "stack":
        cmd_stack(a)
    else:
        sys.exit(cmd_bench(a))


if __name__ == "__main__":
    main()
