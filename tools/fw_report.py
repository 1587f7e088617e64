#!/usr/bin/env python3
"""fw_report - sizes, stack bound, instruction and cycle counts of a firmware image.

    fw_report.py size    DIR          flash / RAM of DIR/rlarm_fw.elf, tables apart
    fw_report.py stack   DIR FUNC     worst-case stack of FUNC from the .ci call graphs
    fw_report.py budget  DIR          flash, RAM and stack of DIR/rlarm_fw.elf against the targets
    fw_report.py bench   ELF --machine M [--target N --aim A] [--f405 HEADER]
                                      instructions per ctrl_step of a bench image under qemu;
                                      with --f405 also the estimated STM32F405 cycles
    fw_report.py counter ELF --qemu Q --machine M
                                      the port's counter around each step of a PIL image's
                                      "B n" command (minstret on RISC-V virt)

Stack: every object was compiled with -fstack-usage -fcallgraph-info=su, so each
.ci file lists its functions' frames ("N bytes (static)") and their calls; the
bound is the deepest path from FUNC (there is no recursion in the controller; an
indirect or unknown callee is an error).

Instructions: qemu-system-arm runs the bench image (tests/fw/bench_main.c: n steps
of firmware/pil/bench.c's bench_run at pseudo-random states inside the accepted
box, then exit) with -singlestep (one guest instruction per translation block) and
-d exec,nochain (one log line per block executed); every logged PC between
entering bench_begin and entering bench_end, except those of the calling loop
(bench_run) and of bench_begin itself, is one executed instruction of the step:
ctrl_step, its return included, and all it calls, library code (the Cortex-M0's
soft float) too.

Cycles on the STM32F405 at 168 MHz (--f405, on the Cortex-M4F -O2 bench image:
the same ctrl_step code and flags as the STM32F405 image's): an ESTIMATE, because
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

Counter: the PIL image (firmware/pil/pil.c) runs under qemu and the host sends
"B n": the reply has the least and most difference of the port's counter
(board_counter) around each of the n steps, the two counter reads and the marker
calls included. On RISC-V virt with -icount shift=0 it is minstret, the retired
instructions; a Cortex-M image reads DWT CYCCNT, which qemu leaves at 0 (on a real
part: cycles).
"""

import argparse
import os
import re
import subprocess
import sys
import tempfile

ARM = "arm-none-eabi-"
RV = "riscv64-unknown-elf-"
# qemu machine options beyond -M (virt: no firmware, minstret counting instructions)
MACHINE_OPTS = {"virt": ["-bios", "none", "-icount", "shift=0"]}
F405_HZ = 168e6
F405_WS = 5
# Targets of the PIL images: flash of the int16 Case 2 controller, RAM with stack
# without learning (the step's instruction targets are bench's --target).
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


def cmd_budget(a):
    """Flash, RAM and stack of the PIL image in DIR against the targets."""
    z = sizes(a.dir)
    frames, edges = callgraph(a.dir)
    stack, _ = worst_stack(frames, edges, "ctrl_step")
    print("%s (%s): flash %d bytes (%.1f KB; tables %d), RAM %d bytes (.data %d + .bss %d + stack %d), "
          "ctrl_step stack %d bytes, instance %d bytes" %
          (a.dir, a.format, z["flash"], z["flash"] / 1024, z["tables"], z["ram"], z["data"], z["bss"],
           z["stack"], stack, z["ctrl"]))
    bad = []
    if a.format == "i16" and z["flash"] > TARGET_FLASH_I16:
        bad.append("flash %d > %d" % (z["flash"], TARGET_FLASH_I16))
    if z["ram"] > TARGET_RAM:
        bad.append("RAM %d > %d" % (z["ram"], TARGET_RAM))
    for b in bad:
        print("%s: TARGET MISSED: %s" % (a.format, b))
    return 1 if bad else 0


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


def qemu_cmd(qemu, machine, elf, serial):
    return [qemu, "-M", machine] + MACHINE_OPTS.get(machine, []) + [
        "-display", "none", "-monitor", "none", "-serial", serial,
        "-semihosting-config", "enable=on,target=native", "-kernel", elf]


def step_traces(elf, qemu, machine, steps):
    """The traced PCs of each ctrl_step call of the bench image ELF under qemu."""
    syms = symbols(elf)
    begin = syms["bench_begin"][0] & ~1
    end = syms["bench_end"][0] & ~1
    # the caller's glue and the opening marker's return are not the step's
    glue = [((v[0] & ~1), (v[0] & ~1) + v[1]) for k, v in syms.items() if k in ("bench_run", "bench_begin")]
    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, "exec.log")
        cmd = qemu_cmd(qemu, machine, elf, "null") + ["-singlestep", "-d", "exec,nochain", "-D", log]
        r = subprocess.run(cmd, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=600)
        if r.returncode != 0:
            raise SystemExit("fw_report: %s on %s failed (%d; 1 = ctrl_init refused the tables, "
                             "2 = a step faulted): %s" % (elf, machine, r.returncode, r.stderr[-500:]))
        pcre = re.compile(r"Trace \d+: 0x[0-9a-f]+ \[[0-9a-f]+/([0-9a-f]+)/")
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
                elif inside and not any(lo <= pc < hi for lo, hi in glue):
                    cur.append(pc)
    if len(traces) != steps:
        raise SystemExit("fw_report: counted %d steps, expected %d" % (len(traces), steps))
    return traces


def cmd_bench(a):
    traces = step_traces(a.elf, a.qemu, a.machine, a.steps)
    insns = [len(t) for t in traces]
    z = sections(a.elf)
    flash = z.get(".text", 0) + z.get(".ARM.exidx", 0) + z.get(".data", 0)
    mean = sum(insns) / len(insns)
    goal = ""
    if a.target:
        goal = " (target <= %d, aim %d)" % (a.target, a.aim) if a.aim else " (target <= %d)" % a.target
    print("%-22s ctrl_step instructions over %d steps: min %d mean %.1f max %d%s%s; image flash %d bytes"
          % (a.label + ":", len(insns), min(insns), mean, max(insns),
             "" if min(insns) == max(insns) else " (NOT constant)", goal, flash))
    if a.f405:
        k = int(re.search(r"#define RLARM_TABLES_K (\d+)u", open(a.f405).read()).group(1))
        lo, hi = estimate_f405(max(traces, key=len), disassembly(a.elf), 2 * k)
        print("%-22s STM32F405 at 168 MHz, 5 flash wait states: ESTIMATED %d..%d cycles per step "
              "(%.2f..%.2f us), from the traced instructions and the Cortex-M4 cycle table, "
              "not measured" % (a.label + ":", lo, hi, 1e6 * lo / F405_HZ, 1e6 * hi / F405_HZ))
    if a.target and max(insns) > a.target:
        print("%s: TARGET MISSED: instructions %d > %d" % (a.label, max(insns), a.target))
        return 1
    return 0


def cmd_counter(a):
    """Send "B n" to the PIL image once its banner is out (a UART drops what comes
    before it is enabled) and print the BENCH reply's counter range."""
    p = subprocess.Popen(qemu_cmd(a.qemu, a.machine, a.elf, "stdio"), stdin=subprocess.PIPE,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    banner = p.stdout.readline()
    if not banner.startswith("RLARM-PIL"):
        p.kill()
        raise SystemExit("fw_report: no banner from %s: %r" % (a.elf, banner))
    p.stdin.write("B %x\nQ\n" % a.steps)
    p.stdin.flush()
    reply = p.stdout.readline().split()
    out, err = p.communicate(timeout=600)
    if p.returncode != 0 or reply[:1] != ["BENCH"] or len(reply) != 5:
        raise SystemExit("fw_report: qemu failed (%d): %s %s %s" % (p.returncode, reply, out, err))
    n, faults, cmin, cmax = (int(v, 16) for v in reply[1:])
    name = "minstret" if a.machine == "virt" else "DWT CYCCNT (0 under qemu)"
    print("%-22s %s around each of %d steps (the two counter reads and the marker calls "
          "included): min %d max %d; %d faulted" % (a.label + ":", name, n, cmin, cmax, faults))
    return 1 if faults else 0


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
    for name in ("bench", "counter"):
        p = sub.add_parser(name)
        p.add_argument("elf")
        p.add_argument("--qemu", default="qemu-system-arm")
        p.add_argument("--machine", default="mps2-an386")
        p.add_argument("--steps", type=int, default=200)
        p.add_argument("--label", default="ctrl_step")
    p = sub.choices["bench"]
    p.add_argument("--target", type=int, default=0, help="most instructions allowed (0: none)")
    p.add_argument("--aim", type=int, default=0)
    p.add_argument("--f405", metavar="HEADER", help="also estimate the STM32F405's cycles (a "
                   "Cortex-M4F image); HEADER: its rlarm_tables_gen.h (for K)")
    a = ap.parse_args()
    if a.cmd == "size":
        cmd_size(a)
    elif a.cmd == "stack":
        cmd_stack(a)
    elif a.cmd == "budget":
        sys.exit(cmd_budget(a))
    elif a.cmd == "counter":
        sys.exit(cmd_counter(a))
    else:
        sys.exit(cmd_bench(a))


if __name__ == "__main__":
    main()
