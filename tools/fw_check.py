#!/usr/bin/env python3
"""fw_check - the firmware tests of `make check` (check-fw).

    fw_check.py --build DIR --rlarm RLARM --qemu QEMU --make MAKE DIRECT.bin HASHED.bin [--goal GOAL.bin]

 1. export round trip: for both tables files (and --goal's, tables of build/rlarm-goal,
    the probe built with the goal build's flags: its controller against numpy's
    CMAC read at the goal inputs goal_inputs gives) and the three formats, the generated
    header compiled into a host probe (tests/fw/export_probe.c) gives back
    every table value: float32 bit for bit, int16 and int8 equal to this tool's
    quantization and within half a step of the float; its arrays' CRC-32 (zlib
    here, ctrl_init's in C) and its period (dt) are the file's; the probe's
    controller gives numpy's CMAC read of mu (float: equal; int16, int8: the
    integers' sum times the scale, bit for bit) at random states; and the same header with one array value edited is
    refused by ctrl_init (CTRL_E_CRC), on the host and at boot of the STM32F405
    image under qemu. The probe built as the firmware is (RLARM_CTRL_FIXED: the
    header's layout compiled in) prints the same bits, and its ctrl_init refuses
    descriptors of another layout or format (CTRL_E_BUILD, before the CRC).
 2. layout mismatch: headers made for another layout must NOT compile
    (tests/fw/layout_probe.c with arm-none-eabi-gcc): K = 8 tables against
    the K = 4 firmware, a size edited in the header, a pinned
    RLARM_EXPECT_LAYOUT_ID of another layout; the right pin compiles; a goal header
    against a firmware without goal inputs, and the other way round.
 3. the images build: MPS2 AN386 and STM32F405 (float32, int16, int8), the on-line
    learning image, RISC-V (qemu virt).
 4. no hosted symbol, in every image: the core and control objects
    (firmware/core/*.o, ctrl.o, super.o) have no undefined symbol but each other's,
    memcpy/memset and libm's expf, fabsf (the reward's, which no image links),
    and no image defines or references __errno, impure_data, malloc, printf and
    friends.
 5. processor in the loop: `rlarm pil` with the MPS2 images (both tables, the
    three formats, every start; direct int8: the first PIL_SHORT), the STM32F405 images (direct float32, hashed int16:
    the step in its timer interrupt) and the RISC-V image (direct float32) on
    the first PIL_SHORT starts, under qemu (skipped with a message when qemu is
    missing).
"""

import argparse
import os
import random
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rlarm_export  # noqa: E402
from rlarm_tables import Tables, write_tables  # noqa: E402

ARM_CC = ["arm-none-eabi-gcc", "-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard",
          "-mfpu=fpv4-sp-d16"]
STRICT = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-Wconversion",
          "-Wdouble-promotion", "-ffp-contract=off", "-Iinclude"]
HOSTED = {"malloc", "free", "calloc", "realloc", "printf", "sprintf", "snprintf", "puts",
          "fopen", "fwrite", "fprintf", "_sbrk", "_write", "_read", "_open", "_close",
          "_exit", "exit", "abort", "__assert_func", "_impure_ptr", "atexit", "__errno",
          "errno", "impure_data", "_impure_data", "_reent", "__malloc_av_", "_malloc_r",
          "_sbrk_r", "_fini", "_init"}
NM = {"arm": "arm-none-eabi-nm", "rv": "riscv64-unknown-elf-nm"}
# Images and their objects: directory under a firmware build, architecture.
IMAGES = (("f32", "arm"), ("i16", "arm"), ("i8", "arm"), ("stm32-f32", "arm"), ("stm32-i16", "arm"),
          ("stm32-i8", "arm"), ("learn", "arm"), ("rv", "rv"))
# The reward (trainer-side: no image links it; the image check proves it) calls libm.
LIBM_REWARD = {"expf", "fabsf"}
CORE_OBJS = ("core/agent.o", "core/cmac.o", "core/goal.o", "core/learner.o", "core/prng.o", "core/reward.o",
             "ctrl/ctrl.o", "ctrl/super.o")
FAILS = []
PIL_SHORT = 20  # starts of the short PIL runs (STM32F405, RISC-V)


def check(ok, what):
    print("fw_check: %s: %s" % ("ok  " if ok else "FAIL", what))
    if not ok:
        FAILS.append(what)


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def f2u(a):
    return np.asarray(a, np.float32).view(np.uint32)


def probe_build(t):
    """The compile flags and sources of a probe of tables t (goal tables: the goal
    build's configuration)."""
    defs = GOAL_DEFS if t.goal_inputs else []
    return defs + ["tests/fw/export_probe.c", "firmware/ctrl/ctrl.c", "firmware/ctrl/super.c",
                   "firmware/core/cmac.c", "firmware/core/goal.c"]


def round_trip(tables_path, fmt, tmp):
    t = Tables.load(tables_path)
    d = os.path.join(tmp, "rt_%s_%d%s" % (fmt, t.size, "_goal" if t.goal_inputs else ""))
    os.makedirs(d)
    r = run([sys.executable, "tools/rlarm_export.py", tables_path, "-o",
             os.path.join(d, "rlarm_tables_gen.h"), "--format", fmt, "--functions", "mu,v"])
    check(r.returncode == 0, "export %s %s" % (tables_path, fmt))
    exes = {}
    for build, defs in (("run-time", []), ("fixed", ["-DRLARM_CTRL_FIXED=1"])):
        exes[build] = os.path.join(d, "probe_" + build)
        r = run(["gcc"] + STRICT + defs + ["-O2", "-I" + d] + probe_build(t) + ["-o", exes[build], "-lm"])
        check(r.returncode == 0, "probe (%s layout) compiles with the %s header%s" % (
            build, fmt, "" if r.returncode == 0 else "\n" + r.stderr[-2000:]))
        if r.returncode:
            return
    # random states inside the accepted box, and a few bad ones
    rng = random.Random(5)
    lo = np.array([0.6854, -100.0, -2.4562, -100.0], np.float32)
    hi = np.array([5.5978, 100.0, 2.4562, 100.0], np.float32)
    X = np.array([[rng.uniform(lo[i], hi[i]) if rng.random() > 0.5 else
                   rng.uniform(-13, 13) if i % 2 else rng.uniform(lo[i], hi[i])
                   for i in range(4)] for _ in range(3000)], np.float32)
    # goal tables: a destination per state, anywhere in the accepted box
    D = np.array([[rng.uniform(-1.0, 1.0) for _ in range(2)] for _ in X], np.float32)
    text = "\n".join(" ".join("%08x" % v for v in f2u(np.concatenate([x, dd]) if t.goal_inputs else x))
                     for x, dd in zip(X, D)) + "\n"
    r = run([exes["run-time"]], input=text)
    check(r.returncode == 0, "probe runs")
    rf = run([exes["fixed"]], input=text)
    fixed = rf.stdout.splitlines()
    # the fixed build refuses descriptors of another layout or format (CTRL_E_BUILD: the
    # layout check comes before the CRC's, which the resized copies would fail), and otherwise
    # prints what the run-time build prints, bit for bit
    refused = [l for l in fixed if l.startswith("refused")]
    check(rf.returncode == 0 and refused == ["refused" + (" %d" % CTRL_E_BUILD) * 5] and
          [l for l in fixed if not l.startswith("refused")] == r.stdout.splitlines(),
          "%s %s: the fixed-layout build refuses 5 other layouts/formats (CTRL_E_BUILD) and equals "
          "the run-time build at %d states (%s)" % (tables_path, fmt, len(X), refused))
    lines = r.stdout.splitlines()
    head = lines[0].split()
    check(int(head[1]) == t.size and int(head[2]) == t.hashed and
          int(head[4], 16) == rlarm_export.layout_id(t) and int(head[5], 16) == t.crc,
          "%s %s: header layout, layout id and source CRC-32 as the file" % (tables_path, fmt))
    # the arrays' CRC-32 from the file's weights (goal tables: after the geometry), with
    # zlib; ctrl_init (C) accepted it
    crc = zlib.crc32(rlarm_export.goal_bytes(t))
    for f in (0, 1, 2):
        col = t.w[:, f]
        if fmt == "f32":
            crc = zlib.crc32(np.asarray(col, "<f4").tobytes(), crc)
        else:
            q, sd = rlarm_export.quantize(col, QMAX[fmt])
            crc = zlib.crc32(struct.pack("<f", sd) + q.astype("<i2" if fmt == "i16" else "i1").tobytes(), crc)
    check(int(head[6], 16) == crc & 0xFFFFFFFF and int(head[7]) == round(t.dt * 1e6) and
          int(head[8], 16) == int(f2u(t.dt)),
          "%s %s: arrays CRC-32 %s = zlib's %08x, dt %s us = the file's %g s" % (
              tables_path, fmt, head[6], crc & 0xFFFFFFFF, head[7], t.dt))
    # one value edited in the header: ctrl_init refuses it, in both builds (the layout
    # is the compiled-in one: the CRC check finds it)
    bad = corrupt_header(os.path.join(d, "rlarm_tables_gen.h"), os.path.join(d, "bad"))
    for build, defs in (("run-time", []), ("fixed", ["-DRLARM_CTRL_FIXED=1"])):
        exe = exes[build] + "_bad"
        r = run(["gcc"] + STRICT + defs + ["-O2", "-I" + bad] + probe_build(t) + ["-o", exe, "-lm"])
        rb = run([exe], input="") if r.returncode == 0 else r
        check(r.returncode == 0 and rb.returncode == 1 and "init failed %d" % CTRL_E_CRC in rb.stdout,
              "%s %s: a header with one mu2 value edited is refused (CTRL_E_CRC, %s build)"
              % (tables_path, fmt, build))
    tabs = {}
    taus = []
    for line in lines[1:]:
        p = line.split()
        if p[0] == "f32":
            tabs[int(p[1])] = (None, np.array([int(v, 16) for v in p[2:]], np.uint32))
        elif p[0] in QMAX:
            scale = np.uint32(int(p[2], 16)).view(np.float32)
            tabs[int(p[1])] = (scale, np.array([int(v) for v in p[3:]], np.int64))
        elif p[0] == "tau":
            taus.append(tuple(int(v, 16) for v in p[1:]))
    check(sorted(tabs) == [0, 1, 2], "%s %s: V, mu1, mu2 exported" % (tables_path, fmt))
    for f, (scale, vals) in sorted(tabs.items()):
        col = t.w[:, f]
        if scale is None:
            check(np.array_equal(vals, f2u(col)), "%s f32 table %d bit-equal" % (tables_path, f))
        else:
            q, sd = rlarm_export.quantize(col, QMAX[fmt])
            err = np.abs(vals * np.float64(scale) - col.astype(np.float64))
            check(np.array_equal(vals, q.astype(np.int64)) and np.float32(sd) == scale and
                  float(err.max()) <= 0.5 * sd * (1 + 1e-3),
                  "%s %s table %d: integers as quantized, max error %.3g <= half step %.3g"
                  % (tables_path, fmt, f, float(err.max()), 0.5 * sd))
    # the controller against numpy's CMAC
    check(len(taus) == len(X), "probe stepped every state")
    if t.goal_inputs:
        # the CMAC input: the readings and the goal inputs goal_inputs gave the probe
        # (check-ctrl-goal proves ctrl_step's are those)
        G = np.array([tau[3:5] for tau in taus], np.uint32).view(np.float32)
        X = np.concatenate([X, G], axis=1)
    out = t.read(X)
    if fmt != "f32":
        # the integers' exact sum (below 2^24: exact in float32) times the scale
        tiles = t.tiles(X)
        for f in (1, 2):
            out[:, f] = tabs[f][1][tiles].sum(axis=-1).astype(np.float32) * tabs[f][0]
    good = np.all((X[:, :4] >= lo) & (X[:, :4] <= hi), axis=1)
    bad = 0
    for n, (a, b, fl) in enumerate(tau[:3] for tau in taus):
        tau = np.array([a, b], np.uint32).view(np.float32)
        if not good[n]:
            bad += fl == 0 or np.any(tau != 0)
            continue
        want = np.clip(out[n, 1:3], np.float32(-20.0), np.float32(20.0))
        bad += fl != 0 or np.any(tau != want)
    check(bad == 0, "%s %s: controller = numpy CMAC at %d states, bit for bit" % (
        tables_path, fmt, len(X)))


CTRL_E_CRC = -6
CTRL_E_BUILD = -7
QMAX = {"i16": rlarm_export.I16_MAX, "i8": rlarm_export.I8_MAX}
GOAL_DEFS = ["-DRLARM_GOAL_INPUTS=2", "-DRLARM_CMAC_CAPACITY=262144u"]  # build/rlarm-goal's


def corrupt_header(path, out_dir):
    """A copy of the header at path, in out_dir, with the first value of the mu2
    array changed (a flash corruption the CRC must catch); returns out_dir."""
    lines = open(path).read().split("\n")
    at = next(i for i, l in enumerate(lines) if "rlarm_tables_mu2[RLARM_TABLES_SIZE] = {" in l) + 1
    first, rest = lines[at].split(",", 1)
    v = first.strip()
    if v.endswith("f"):
        new = "1.0f" if float(v[:-1]) != 1.0 else "2.0f"
    else:
        new = str(int(v) + 1 if int(v) < 127 else int(v) - 1)
    lines[at] = "    " + new + "," + rest
    os.makedirs(out_dir, exist_ok=True)
    open(os.path.join(out_dir, "rlarm_tables_gen.h"), "w").write("\n".join(lines))
    return out_dir


def boot_refuses(direct, tmp, mk, qemu):
    """The STM32F405 image built with a corrupted header: at boot ctrl_init
    refuses it and the safe state ends the run with a failure."""
    fw = os.path.join(tmp, "fwbad")
    r = run([sys.executable, "tools/rlarm_export.py", direct, "-o",
             os.path.join(tmp, "good.h"), "--format", "f32", "--functions", "mu"])
    corrupt_header(os.path.join(tmp, "good.h"), os.path.join(fw, "f32"))
    elf = os.path.join(fw, "stm32-f32", "rlarm_fw.elf")
    r = run(mk + ["--no-print-directory", elf, "EXPORT_TABLES=" + direct, "FW=" + fw])
    if r.returncode != 0:
        check(False, "build the STM32F405 image with a corrupted header\n" + r.stderr[-1500:])
        return
    r = run([qemu, "-M", "netduinoplus2", "-display", "none", "-monitor", "none", "-serial", "stdio",
             "-semihosting-config", "enable=on,target=native", "-kernel", elf],
            input="", timeout=60)
    check(r.returncode != 0 and ("FAIL ctrl_init %08x" % -CTRL_E_CRC) in r.stdout,
          "STM32F405 image with corrupted tables: refused at boot, safe state, qemu exit %d (%s)"
          % (r.returncode, r.stdout.strip()))


def compile_fails(header_dir, defs, tmp):
    r = run(ARM_CC + STRICT + ["-I" + header_dir] + defs +
            ["-c", "tests/fw/layout_probe.c", "-o", os.path.join(tmp, "probe.o")])
    return r.returncode != 0, r.stderr


def layout_mismatch(direct_path, tmp):
    t = Tables.load(direct_path)
    # K = 8 tables of a small layout
    d8 = os.path.join(tmp, "k8")
    os.makedirs(d8)
    size = 8 * 4 * 4 * 2 * 3
    write_tables(os.path.join(d8, "k8.bin"), K=8, lo=[0, -12, -2, -12], width=[1, 4, 1, 4],
                 q=[4, 4, 2, 3], size=size, weights=np.zeros((size, 5), np.float32))
    run([sys.executable, "tools/rlarm_export.py", os.path.join(d8, "k8.bin"), "-o",
         os.path.join(d8, "rlarm_tables_gen.h")])
    failed, err = compile_fails(d8, [], tmp)
    check(failed and "tables_K_matches_config" in err,
          "a K = 8 header does not compile against the K = 4 firmware")
    # the real header compiles; pinned to its own layout it compiles; pinned to another, not
    dr = os.path.join(tmp, "real")
    os.makedirs(dr)
    run([sys.executable, "tools/rlarm_export.py", direct_path, "-o",
         os.path.join(dr, "rlarm_tables_gen.h"), "--format", "i16"])
    failed, err = compile_fails(dr, [], tmp)
    check(not failed, "the matching header compiles%s" % (err[-500:] if failed else ""))
    lid = rlarm_export.layout_id(t)
    failed, _ = compile_fails(dr, ["-DRLARM_EXPECT_LAYOUT_ID=0x%08xu" % lid], tmp)
    check(not failed, "pinned to its own layout id it compiles")
    failed, err = compile_fails(dr, ["-DRLARM_EXPECT_LAYOUT_ID=0x%08xu" % (lid ^ 1)], tmp)
    check(failed and "another CMAC layout" in err, "pinned to another layout id it does not")
    failed, err = compile_fails(dr, ["-DRLARM_CMAC_K=8"], tmp)
    check(failed and "tables_K_matches_config" in err, "a K = 8 firmware rejects the K = 4 header")
    # a header whose size was edited
    h = open(os.path.join(dr, "rlarm_tables_gen.h")).read()
    h = h.replace("#define RLARM_TABLES_SIZE %du" % t.size, "#define RLARM_TABLES_SIZE %du" % (t.size // 2))
    de = os.path.join(tmp, "edited")
    os.makedirs(de)
    open(os.path.join(de, "rlarm_tables_gen.h"), "w").write(h)
    failed, err = compile_fails(de, [], tmp)
    check(failed and "tables_size_consistent" in err, "a header with an edited size does not compile")
    failed, err = compile_fails(dr, GOAL_DEFS, tmp)
    check(failed and "tables_goal_inputs_match_config" in err,
          "a header without goal inputs does not compile in a goal firmware")


def goal_mismatch(goal_path, tmp):
    """A goal header compiles in the goal firmware only."""
    d = os.path.join(tmp, "goalhdr")
    os.makedirs(d)
    run([sys.executable, "tools/rlarm_export.py", goal_path, "-o", os.path.join(d, "rlarm_tables_gen.h"),
         "--format", "i8", "--functions", "mu"])
    failed, err = compile_fails(d, GOAL_DEFS, tmp)
    check(not failed, "a goal header compiles in a goal firmware%s" % (err[-500:] if failed else ""))
    failed, err = compile_fails(d, [], tmp)
    check(failed and "tables_goal_inputs_match_config" in err,
          "a goal header does not compile in a firmware without goal inputs")


def hosted_symbols(fw_dir):
    for v, arch in IMAGES:
        elf = os.path.join(fw_dir, v, "rlarm_fw.elf")
        if not os.path.exists(elf):
            continue
        objs = [os.path.join(fw_dir, v, "obj/firmware", p) for p in CORE_OBJS]
        r = run([NM[arch]] + objs)
        defined = run([NM[arch], "--defined-only"] + objs).stdout
        own = {l.split()[-1] for l in defined.splitlines() if len(l.split()) == 3}
        und = {l.split()[-1] for l in r.stdout.splitlines() if l.split()[:1] == ["U"]}
        extra = und - own - {"memcpy", "memset"} - LIBM_REWARD
        check(r.returncode == 0 and not extra,
              "%s: the core and control objects need nothing outside but memcpy/memset and "
              "the reward's libm (%s)" % (v, sorted(und - own)))
        r = run([NM[arch], elf])
        names = {l.split()[-1] for l in r.stdout.splitlines() if l.strip()}
        check(r.returncode == 0 and not (names & HOSTED),
              "%s image links no errno, impure_data, malloc, printf, syscall (%s)"
              % (v, sorted(names & HOSTED)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--rlarm", required=True)
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--qemu-rv", default="qemu-system-riscv32")
    ap.add_argument("--make", default="make")
    ap.add_argument("--goal", help="tables of build/rlarm-goal: their export round trip too")
    ap.add_argument("tables", nargs=2, help="direct and hashed tables files")
    a = ap.parse_args()
    direct, hashed = a.tables
    with tempfile.TemporaryDirectory() as tmp:
        for path in (direct, hashed) + ((a.goal,) if a.goal else ()):
            for fmt in ("f32", "i16", "i8"):
                round_trip(path, fmt, tmp)
        layout_mismatch(direct, tmp)
        if a.goal:
            goal_mismatch(a.goal, tmp)
    mk = a.make.split()
    fw = {}
    for name, path in (("direct", direct), ("hashed", hashed)):
        fw[name] = os.path.join(os.path.dirname(path), "fw")
        r = run(mk + ["--no-print-directory", "firmware", "EXPORT_TABLES=" + path, "FW=" + fw[name]])
        check(r.returncode == 0, "make firmware (%s tables)%s" % (
            name, "" if r.returncode == 0 else "\n" + r.stdout[-1500:] + r.stderr[-1500:]))
        if r.returncode == 0:
            print("\n".join(l for l in r.stdout.splitlines() if l.startswith(("==", "flash", "RAM", "stack"))))
    r = run(mk + ["--no-print-directory", "firmware-riscv", "EXPORT_TABLES=" + direct, "FW=" + fw["direct"]])
    check(r.returncode == 0, "make firmware-riscv: the same sources link for RV32IMAFC%s" % (
        "" if r.returncode == 0 else "\n" + r.stderr[-1500:]))
    r = run(mk + ["--no-print-directory", "firmware-learn", "EXPORT_TABLES=" + hashed, "FW=" + fw["hashed"]])
    check(r.returncode == 0, "make firmware-learn (on-line learning image, hashed 4096 cells)%s" % (
        "" if r.returncode == 0 else "\n" + r.stderr[-1500:]))
    for name in fw:
        hosted_symbols(fw[name])
    if shutil.which(a.qemu) is None or shutil.which(a.qemu_rv) is None:
        print("fw_check: SKIPPED processor-in-the-loop: %s or %s not found (sh tools/deps.sh pil)"
              % (a.qemu, a.qemu_rv))
    else:
        with tempfile.TemporaryDirectory() as tmp:
            boot_refuses(direct, tmp, mk, a.qemu)
        runs = []
        short = ["--starts", str(PIL_SHORT)]
        for name, path in (("direct", direct), ("hashed", hashed)):
            for fmt in ("f32", "i16", "i8"):
                # int8 direct on the first PIL_SHORT starts only, to keep make check short
                runs.append(("MPS2 AN386", name, path, fmt, "mps2-an386", a.qemu, fmt,
                             short if (name, fmt) == ("direct", "i8") else []))
        runs.append(("STM32F405", "direct", direct, "f32", "netduinoplus2", a.qemu, "stm32-f32", short))
        runs.append(("STM32F405", "hashed", hashed, "i16", "netduinoplus2", a.qemu, "stm32-i16", short))
        runs.append(("RISC-V virt", "direct", direct, "f32", "virt", a.qemu_rv, "rv", short))
        jobs = []
        for board, name, path, fmt, machine, qemu, sub, extra in runs:
            cmd = [a.rlarm, "pil", "--tables", path, "--format", fmt, "--machine", machine,
                   "--firmware", os.path.join(fw[name], sub, "rlarm_fw.elf"), "--qemu", qemu] + extra
            jobs.append(("%s, %s tables, %s" % (board, name, fmt),
                         subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                          text=True)))
            if len(jobs) % 2 == 0:  # two at a time: the machine has two cores
                for j in jobs[-2:]:
                    j[1].wait()
        for what, p in jobs:
            out, _ = p.communicate()
            print(out.rstrip())
            check(p.returncode == 0, "PIL agreement, " + what)
    if FAILS:
        print("fw_check: %d FAILED" % len(FAILS))
        sys.exit(1)
    print("fw_check: all passed")


if __name__ == "__main__":
    main()
